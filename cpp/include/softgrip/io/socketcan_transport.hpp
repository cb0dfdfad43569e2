// SocketCAN link: a raw CAN_RAW socket bound to a named interface (can0, vcan0), the
// protocol mapped onto CAN frames by can_mapping.hpp / docs/softgrip.dbc.
#pragma once

#include <string>

#include "softgrip/io/can_mapping.hpp"
#include "softgrip/io/transport.hpp"

namespace softgrip::io {

class SocketCanTransport : public Transport {
 public:
  /// @throw TransportError if the interface does not exist ("CAN interface 'can0' not
  /// found"), is down, or the socket cannot be opened (no CAN support in the kernel).
  explicit SocketCanTransport(const std::string& interface);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  bool send(const Message& m) override;
  RecvStatus receive(Message& out, std::chrono::nanoseconds timeout) override;
  LinkStats stats() const override;
  std::string describe() const override { return "can:" + interface_; }

 private:
  int fd_ = -1;
  std::string interface_;
  CanAssembler assembler_;
  LinkStats stats_;
};

}  // namespace softgrip::io
