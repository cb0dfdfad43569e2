#include "tip_sender.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "softgrip/io/tip_datagram.hpp"
#include "softgrip/io/tip_receiver.hpp"

namespace softgrip::apps {

namespace {
std::int64_t monotonicUs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
}  // namespace

TipSender::TipSender(const std::string& to, int finger, const TipSenderFaults& faults)
    : finger_(finger), faults_(faults) {
  static_assert(sizeof(addr_) >= sizeof(sockaddr_in), "address storage");
  std::string host;
  int port = 0;
  io::parseHostPort(to, host, port);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, host.c_str(), &a.sin_addr);
  std::memcpy(addr_, &a, sizeof(a));
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error("--tip-udp: socket(): " + std::string(std::strerror(errno)));
}

TipSender::~TipSender() {
  if (fd_ >= 0) ::close(fd_);
}

void TipSender::send(const std::uint8_t* p, std::size_t n) {
  // Non-blocking: a receiver that is not (yet) listening is no error for a camera.
  ::sendto(fd_, p, n, 0, reinterpret_cast<const sockaddr*>(addr_), sizeof(sockaddr_in));
}

void TipSender::onSample(double t, const TipSample& tip) {
  if (faults_.malformed_at_s >= 0 && t >= faults_.malformed_at_s && malformed_sent_ < std::uint64_t(faults_.malformed_count)) {
    // Cycle through the ways a datagram is refused: bad CRC, short, foreign version.
    io::TipSample s;
    s.finger = static_cast<std::uint8_t>(finger_);
    s.status = io::TipStatus::Valid;
    s.x = 0.5f, s.y = 0.5f;  // far off the finger: accepted, it would be obvious in the log
    s.capture_time_us = static_cast<std::uint64_t>(monotonicUs());
    s.seq = last_seq_ + 1000000u;
    const std::size_t n = io::encodeTipDatagram(s, buf_, malformed_sent_ % 3 == 2 ? 99 : io::kTipStreamVersion);
    if (malformed_sent_ % 3 == 0) buf_[10] ^= 0x5A;  // a payload byte: the CRC no longer matches
    send(buf_, malformed_sent_ % 3 == 1 ? n - 7 : n);
    ++malformed_sent_;
  }
  if (tip.seq == last_seq_ && have_seq_) return;
  if (tip.seq == 0 && !tip.valid && !have_seq_ && tip.t == 0.0) return;  // no frame released yet
  last_seq_ = tip.seq;
  have_seq_ = true;
  if (faults_.silent_at_s >= 0 && t >= faults_.silent_at_s && t < faults_.silent_at_s + faults_.silent_ms * 1e-3)
    return;
  io::TipSample s;
  s.finger = static_cast<std::uint8_t>(finger_);
  s.status = tip.valid ? io::TipStatus::Valid : io::TipStatus::Lost;
  s.seq = tip.seq;
  const double age_s = t - tip.t;  // the camera's latency: captured that long ago
  const std::int64_t now_us = monotonicUs();
  s.capture_time_us = static_cast<std::uint64_t>(now_us - static_cast<std::int64_t>(age_s * 1e6));
  if (faults_.future_at_s >= 0 && t >= faults_.future_at_s && !future_sent_) {
    s.capture_time_us += static_cast<std::uint64_t>(faults_.future_s * 1e6);
    future_sent_ = true;
  }
  s.latency_us = static_cast<std::uint32_t>(age_s * 1e6);
  s.x = static_cast<float>(tip.x.x());
  s.y = static_cast<float>(tip.x.y());
  s.quality_um = tip.valid ? 0 : io::kTipNoQuality;
  const std::size_t n = io::encodeTipDatagram(s, buf_);
  if (n > 0) {
    send(buf_, n);
    ++sent_;
  }
}

}  // namespace softgrip::apps
