#include "softgrip/io/socketcan_transport.hpp"

#include "softgrip/io/monotonic_clock.hpp"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "softgrip/io/errors.hpp"

namespace softgrip::io {

SocketCanTransport::SocketCanTransport(const std::string& interface) : interface_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw TransportError("invalid CAN interface name '" + interface + "'");
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0)
    throw TransportError(std::string("cannot open a CAN socket (no SocketCAN in this kernel?): ") +
                         std::strerror(errno));
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int e = errno;
    ::close(fd_);
    throw TransportError("CAN interface '" + interface + "' not found (" + std::strerror(e) +
                         "); for a virtual bus: ip link add dev " + interface +
                         " type vcan && ip link set up " + interface);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int e = errno;
    ::close(fd_);
    throw TransportError("cannot bind to CAN interface '" + interface + "': " + std::strerror(e));
  }
}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanTransport::send(const Message& m) {
  CanFrame frames[kMaxCanFrames];
  const int n = toCanFrames(m, frames);
  if (n == 0) throw TransportError("message not representable on CAN (a count above 4095, or a channel count outside 1..16)");
  for (int i = 0; i < n; ++i) {
    can_frame cf{};
    cf.can_id = frames[i].id;
    cf.can_dlc = frames[i].dlc;
    std::memcpy(cf.data, frames[i].data, 8);
    const ssize_t w = ::write(fd_, &cf, sizeof(cf));
    if (w != static_cast<ssize_t>(sizeof(cf))) {
      if (w < 0 && (errno == EAGAIN || errno == ENOBUFS)) {
        ++stats_.tx_dropped;
        return false;
      }
      throw TransportError("write to CAN interface '" + interface_ + "': " + std::strerror(errno));
    }
    stats_.bytes_out += frames[i].dlc;
  }
  return true;
}

RecvStatus SocketCanTransport::receive(Message& out, std::chrono::nanoseconds timeout) {
  const std::int64_t deadline = monotonicNs() + timeout.count();
  for (;;) {
    can_frame cf{};
    const ssize_t r = ::read(fd_, &cf, sizeof(cf));
    if (r == static_cast<ssize_t>(sizeof(cf))) {
      if (cf.can_id & (CAN_ERR_FLAG | CAN_RTR_FLAG | CAN_EFF_FLAG)) continue;  // not ours
      CanFrame f;
      f.id = cf.can_id & CAN_SFF_MASK;
      f.dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
      std::memcpy(f.data, cf.data, 8);
      stats_.bytes_in += f.dlc;
      const auto res = assembler_.feed(f, out);
      if (res == CanAssembler::Result::Message) {
        const auto* h = std::get_if<HelloAck>(&out.payload);
        if (h != nullptr && h->version != kProtocolVersion) {
          ++stats_.version_mismatches;
          stats_.last_foreign_version = h->version;
          return RecvStatus::ForeignVersion;
        }
        return RecvStatus::Message;
      }
      continue;
    }
    if (r < 0 && errno != EAGAIN && errno != EINTR)
      throw TransportError("read from CAN interface '" + interface_ + "': " + std::strerror(errno));
    const std::int64_t left = deadline - monotonicNs();
    if (left <= 0) return RecvStatus::Timeout;
    pollfd p{fd_, POLLIN, 0};
    ::poll(&p, 1, static_cast<int>((left + 999999) / 1000000));
  }
}

LinkStats SocketCanTransport::stats() const {
  LinkStats s = stats_;
  s.frames_ok = assembler_.accepted();
  s.frames_rejected = assembler_.rejected();
  return s;
}

}  // namespace softgrip::io
