#include "softgrip/io/serial_transport.hpp"

#include "softgrip/io/monotonic_clock.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <string>
#include <cstring>

#include "softgrip/io/errors.hpp"

namespace softgrip::io {

namespace {
std::string sysError(const std::string& what, const std::string& name) {
  return what + " " + name + ": " + std::strerror(errno);
}
int toMs(std::chrono::nanoseconds t) {
  if (t.count() <= 0) return 0;
  return static_cast<int>((t.count() + 999999) / 1000000);
}
}  // namespace

unsigned SerialTransport::baudConstant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 2000000: return B2000000;
    case 3000000: return B3000000;
    case 4000000: return B4000000;
    default: return 0;
  }
}

void makeRaw(int fd, int baud, const std::string& name) {
  termios tio;
  if (tcgetattr(fd, &tio) != 0) throw TransportError(sysError("not a serial device:", name));
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (baud != 0) {
    const unsigned b = SerialTransport::baudConstant(baud);
    if (b == 0) throw TransportError("unsupported baud rate " + std::to_string(baud) + " for " + name);
    cfsetispeed(&tio, b);
    cfsetospeed(&tio, b);
  }
  if (tcsetattr(fd, TCSANOW, &tio) != 0) throw TransportError(sysError("cannot configure", name));
}

SerialTransport::SerialTransport(const std::string& device, int baud) : name_(device) {
  if (baudConstant(baud) == 0)
    throw TransportError("unsupported baud rate " + std::to_string(baud) + " for " + device);
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw TransportError(sysError("cannot open serial device", device));
  try {
    makeRaw(fd_, baud, device);
  } catch (...) {
    ::close(fd_);
    throw;
  }
  tcflush(fd_, TCIOFLUSH);  // drop whatever the board sent before we were listening
}

SerialTransport SerialTransport::fromFd(int fd, const std::string& name) {
  const int fl = fcntl(fd, F_GETFL);
  if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) != 0) throw TransportError(sysError("bad fd for", name));
  if (isatty(fd)) makeRaw(fd, 0, name);
  return SerialTransport(fd, name);
}

SerialTransport::SerialTransport(SerialTransport&& o) noexcept
    : fd_(o.fd_), name_(std::move(o.name_)), decoder_(o.decoder_), rx_pos_(o.rx_pos_),
      rx_len_(o.rx_len_), extra_(o.extra_) {
  std::memcpy(rx_, o.rx_, sizeof(rx_));
  o.fd_ = -1;
}

SerialTransport::~SerialTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool SerialTransport::sendRaw(const std::uint8_t* data, std::size_t n) {
  std::size_t done = 0;
  const std::int64_t give_up = monotonicNs() + 2000000;  // 2 ms: never stall the loop longer
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK) throw TransportError(sysError("write to", name_));
    const std::int64_t left = give_up - monotonicNs();
    if (left <= 0) {
      ++extra_.tx_dropped;
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, 1);
  }
  extra_.bytes_out += n;
  return true;
}

bool SerialTransport::send(const Message& m) {
  std::uint8_t frame[kMaxFrame];
  const std::size_t n = encodeFrame(m, frame);
  if (n == 0)  // a programming error: every caller builds messages of 1..kMaxChannels channels
    throw std::invalid_argument(std::string("serial link: cannot encode a ") +
                                typeName(static_cast<std::uint8_t>(typeOf(m.payload))) +
                                " of other than 1.." + std::to_string(kMaxChannels) + " channels");
  return sendRaw(frame, n);
}

// Reads what is available, waiting up to timeout_ms for the first byte.
SerialTransport::Fill SerialTransport::fill(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  // A signal ends the wait (as a timeout): the caller checks its stop flag now, instead of
  // after another full timeout (a SIGINT during the handshake is acted on at once).
  if (r < 0 && errno == EINTR) return Fill::Interrupted;
  if (r < 0) throw TransportError(sysError("poll on", name_));
  if (r == 0) return Fill::Timeout;
  if (p.revents & POLLNVAL) throw TransportError("link error on " + name_ + " (not open)");
  const ssize_t n = ::read(fd_, rx_, sizeof(rx_));
  if (n > 0) {
    rx_pos_ = 0;
    rx_len_ = static_cast<std::size_t>(n);
    extra_.bytes_in += rx_len_;
    return Fill::Data;
  }
  if (n == 0 || (n < 0 && errno == EIO) || (p.revents & (POLLHUP | POLLERR)))
    throw TransportError("link closed: " + name_ + " (the other end hung up)");
  if (errno == EAGAIN) return Fill::Timeout;
  if (errno == EINTR) return Fill::Interrupted;
  throw TransportError(sysError("read from", name_));
}

RecvStatus SerialTransport::receive(Message& out, std::chrono::nanoseconds timeout) {
  const std::int64_t deadline = monotonicNs() + timeout.count();
  for (;;) {
    while (rx_pos_ < rx_len_) {
      const auto r = decoder_.feed(rx_[rx_pos_++], out);
      if (r == FrameDecoder::Result::Message) return RecvStatus::Message;
      if (r == FrameDecoder::Result::ForeignVersion) return RecvStatus::ForeignVersion;
    }
    const std::int64_t left = deadline - monotonicNs();
    const Fill f = fill(left > 0 ? toMs(std::chrono::nanoseconds(left)) : 0);
    if (f == Fill::Interrupted || (f == Fill::Timeout && left <= 0)) return RecvStatus::Timeout;
  }
}

LinkStats SerialTransport::stats() const {
  LinkStats s = extra_;
  const DecoderStats& d = decoder_.stats();
  s.frames_ok = d.frames_ok;
  s.frames_rejected = d.frames_rejected;
  s.version_mismatches = d.version_mismatches;
  s.last_foreign_version = d.last_foreign_version;
  return s;
}

}  // namespace softgrip::io
