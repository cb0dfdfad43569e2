// A message-level link to the rig's board. Implementations: SerialTransport (termios, COBS
// frames) and SocketCanTransport (raw CAN, docs/softgrip.dbc). receive() and send() do not
// allocate, so the control thread may call them.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "softgrip/io/messages.hpp"

namespace softgrip::io {

struct LinkStats {
  std::uint64_t frames_ok = 0;
  std::uint64_t frames_rejected = 0;     ///< corrupt, truncated, unknown: counted and dropped
  std::uint64_t version_mismatches = 0;  ///< well-formed frames of another protocol version
  int last_foreign_version = -1;
  std::uint64_t bytes_in = 0, bytes_out = 0;
  std::uint64_t tx_dropped = 0;  ///< sends that would have blocked (peer not reading)
};

enum class RecvStatus { Message, Timeout, ForeignVersion };

class Transport {
 public:
  virtual ~Transport() = default;
  /// Sends one message. Returns false if the link would block (counted in tx_dropped).
  /// @throw TransportError if the device failed or the peer closed the link.
  virtual bool send(const Message& m) = 0;
  /// Waits up to `timeout` (0: only what is readable now) for the next valid message.
  /// Corrupt frames are counted and skipped. ForeignVersion: a CRC-valid frame of another
  /// protocol version arrived (stats().last_foreign_version).
  /// @throw TransportError if the device failed or the peer closed the link.
  virtual RecvStatus receive(Message& out, std::chrono::nanoseconds timeout) = 0;
  virtual LinkStats stats() const = 0;
  virtual std::string describe() const = 0;
};

}  // namespace softgrip::io
