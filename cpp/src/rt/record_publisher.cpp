#include "softgrip/rt/record_publisher.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>

#include "softgrip/io/tip_receiver.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the feed's values are the host's doubles: little-endian");

namespace softgrip::rt {

namespace {
constexpr std::size_t kPrefix = 12, kRowsHead = kPrefix + 16;

void put(std::vector<unsigned char>& b, const void* p, std::size_t n) {
  const auto* c = static_cast<const unsigned char*>(p);
  b.insert(b.end(), c, c + n);
}
}  // namespace

RecordPublisher::RecordPublisher(const std::string& address, const std::string& header, std::size_t columns)
    : address_(address), header_(header), columns_(columns), run_id_(std::random_device{}()) {
  if (columns == 0) throw std::invalid_argument("record feed: a record of no columns");
  std::string host;
  int port = 0;
  io::parseHostPort(address, host, port);
  if (port == 0) throw std::invalid_argument("'" + address + "': the view's port must not be 0");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  std::memcpy(addr_, &a, sizeof(a));
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("record feed: socket(): " + std::string(std::strerror(errno)));
  const std::size_t per_row = 8 * columns;
  rows_per_datagram_ = per_row >= kFeedMaxPayload ? 1 : kFeedMaxPayload / per_row;
  buf_.reserve(kRowsHead + rows_per_datagram_ * per_row + header.size());
  sendHeader();
}

RecordPublisher::~RecordPublisher() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordPublisher::prefix(std::uint8_t kind) {
  buf_.clear();
  const unsigned char head[8] = {'S', 'G', 'R', 'L', kRecordFeedVersion, kind, 0, 0};
  put(buf_, head, sizeof(head));
  put(buf_, &run_id_, 4);
}

bool RecordPublisher::send() {
  // MSG_DONTWAIT: a full socket buffer or an unreachable view drops the datagram, never waits.
  const ssize_t n = ::sendto(fd_, buf_.data(), buf_.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(addr_),
                             sizeof(sockaddr_in));
  if (n == static_cast<ssize_t>(buf_.size())) {
    datagrams_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  return false;
}

void RecordPublisher::sendHeader() {
  prefix(kFeedHeader);
  put(buf_, header_.data(), header_.size());
  send();
  last_header_ = std::chrono::steady_clock::now();
}

void RecordPublisher::row(std::uint64_t index, const double* values, std::size_t n) {
  if (n != columns_) throw std::logic_error("record feed: a row of " + std::to_string(n) + " values for " +
                                            std::to_string(columns_) + " columns");
  if (pending_ > 0 && index != first_ + pending_) sendRows();  // rows in one datagram are consecutive
  if (pending_ == 0) {
    prefix(kFeedRows);
    first_ = index;
    const std::uint32_t cols = static_cast<std::uint32_t>(columns_), zero = 0;
    put(buf_, &first_, 8);
    put(buf_, &zero, 4);  // the row count, filled in by sendRows()
    put(buf_, &cols, 4);
  }
  put(buf_, values, 8 * n);
  if (++pending_ == rows_per_datagram_) sendRows();
}

void RecordPublisher::sendRows() {
  if (pending_ == 0) return;
  std::memcpy(buf_.data() + kPrefix + 8, &pending_, 4);
  (send() ? rows_sent_ : rows_dropped_).fetch_add(pending_, std::memory_order_relaxed);
  pending_ = 0;
}

void RecordPublisher::flush() {
  sendRows();
  if (std::chrono::steady_clock::now() - last_header_ >= std::chrono::milliseconds(kHeaderEveryMs)) sendHeader();
}

}  // namespace softgrip::rt
