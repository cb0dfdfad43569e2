// Serial link (USB-CDC or UART) to the board: termios raw mode 8N1, no flow control,
// non-blocking I/O with poll(2) timeouts, COBS frames (frame_codec.hpp).
#pragma once

#include <string>

#include "softgrip/io/frame_codec.hpp"
#include "softgrip/io/transport.hpp"

namespace softgrip::io {

class SerialTransport : public Transport {
 public:
  /// Opens `device` (e.g. /dev/ttyACM0 or a pty) in raw mode at `baud`.
  /// @throw TransportError naming the device and the reason (missing, no permission,
  /// unsupported baud rate, not a tty).
  SerialTransport(const std::string& device, int baud);
  /// Takes ownership of an open file descriptor (a pty master, a socketpair); raw mode is
  /// applied if it is a tty.
  static SerialTransport fromFd(int fd, const std::string& name);
  SerialTransport(SerialTransport&& o) noexcept;
  SerialTransport& operator=(SerialTransport&&) = delete;
  SerialTransport(const SerialTransport&) = delete;
  ~SerialTransport() override;

  bool send(const Message& m) override;
  RecvStatus receive(Message& out, std::chrono::nanoseconds timeout) override;
  LinkStats stats() const override;
  std::string describe() const override { return name_; }
  int fd() const { return fd_; }
  /// Writes raw bytes (fault injection in the virtual rig, tests). Same semantics as send().
  bool sendRaw(const std::uint8_t* data, std::size_t n);

  /// Maps a baud rate to its termios constant; 0 if unsupported.
  static unsigned baudConstant(int baud);

 private:
  SerialTransport(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}
  enum class Fill { Data, Timeout, Interrupted };
  Fill fill(int timeout_ms);  ///< Interrupted: a signal arrived (the caller checks its stop flag)

  int fd_ = -1;
  std::string name_;
  FrameDecoder decoder_;
  std::uint8_t rx_[512];
  std::size_t rx_pos_ = 0, rx_len_ = 0;
  LinkStats extra_;
};

/// Puts a tty into raw 8N1 mode at `baud` (0: leave the speed). @throw TransportError.
void makeRaw(int fd, int baud, const std::string& name);

}  // namespace softgrip::io
