#include "softgrip/io/tip_receiver.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "softgrip/io/errors.hpp"
#include "softgrip/io/monotonic_clock.hpp"

namespace softgrip::io {

void parseHostPort(const std::string& s, std::string& host, int& port) {
  const std::size_t colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == s.size())
    throw std::invalid_argument("'" + s + "': expected HOST:PORT (e.g. 127.0.0.1:47000)");
  host = s.substr(0, colon);
  const std::string p = s.substr(colon + 1);
  char* end = nullptr;
  const long v = std::strtol(p.c_str(), &end, 10);
  if (*end != '\0' || v < 0 || v > 65535)
    throw std::invalid_argument("'" + s + "': port '" + p + "' is not in [0, 65535]");
  in_addr a{};
  if (inet_pton(AF_INET, host.c_str(), &a) != 1)
    throw std::invalid_argument("'" + s + "': host '" + host + "' is not a numeric IPv4 address");
  port = static_cast<int>(v);
}

TipReceiver::TipReceiver(const std::string& bind, int finger, int fingers)
    : first_(finger), fingers_(fingers), bind_(bind) {
  if (finger < 0 || finger >= kTipFingers)
    throw std::invalid_argument("tip finger " + std::to_string(finger) + ": must be in 0.." +
                                std::to_string(kTipFingers - 1));
  if (fingers < 1 || finger + fingers > kTipFingers)
    throw std::invalid_argument("tip fingers " + std::to_string(finger) + ".." + std::to_string(finger + fingers - 1) +
                                ": at least one, all within 0.." + std::to_string(kTipFingers - 1));
  std::string host;
  int port = 0;
  parseHostPort(bind, host, port);
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw TransportError("tip stream: socket(): " + std::string(std::strerror(errno)));
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  inet_pton(AF_INET, host.c_str(), &addr.sin_addr);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw TransportError("tip stream: cannot bind " + bind + ": " + why);
  }
  socklen_t len = sizeof(addr);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = ntohs(addr.sin_port);
}

TipReceiver::~TipReceiver() {
  if (fd_ >= 0) ::close(fd_);
}

const TipReceiver::Finger& TipReceiver::at(int slot) const {
  if (slot < 0 || slot >= fingers_)
    throw std::out_of_range("tip receiver on " + bind_ + " has slots 0.." + std::to_string(fingers_ - 1) +
                            " (fingers " + std::to_string(first_) + ".." + std::to_string(first_ + fingers_ - 1) +
                            "), not " + std::to_string(slot));
  return finger_[slot];
}

bool TipReceiver::poll() { return poll(monotonicNs() / 1000); }

bool TipReceiver::poll(std::int64_t now_us) {
  bool fresh = false;
  for (;;) {
    const ssize_t n = ::recv(fd_, buf_, sizeof(buf_), MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fresh;  // EAGAIN: drained (any other error: the stream goes stale, the watchdog acts)
    }
    ++counts_.received;
    TipSample s;
    int version = 0;
    const TipReject r = decodeTipDatagram(buf_, static_cast<std::size_t>(n), s, version);
    if (r == TipReject::ForeignVersion) {
      ++counts_.foreign_version;
      continue;
    }
    if (r != TipReject::None) {
      ++counts_.malformed;
      continue;
    }
    if (!serves(s.finger)) {
      ++counts_.foreign_finger;
      continue;
    }
    // seq is the camera frame number (each finger's own sequence, though the fingers of a
    // frame share it): a frame not newer than this finger's newest is late (reordered by the
    // network) or a duplicate. Wrap-around: newer if the signed difference is > 0.
    if (static_cast<std::int64_t>(s.capture_time_us) - now_us > kTipMaxLeadUs) {
      ++counts_.from_future;
      continue;
    }
    Finger& f = finger_[s.finger - first_];
    if (f.have && static_cast<std::int32_t>(s.seq - f.newest.seq) <= 0) {
      ++counts_.out_of_order;
      continue;
    }
    f.newest = s;
    f.have = true;
    if (s.valid()) f.newest_valid = s, f.have_valid = true;
    ++counts_.accepted;
    fresh = true;
  }
}

}  // namespace softgrip::io
