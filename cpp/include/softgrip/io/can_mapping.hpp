// The protocol's messages on classic CAN (11-bit ids, <= 8 data bytes), as described by
// docs/softgrip.dbc. CAN has its own CRC and framing, so only the content is mapped:
// byte 0 of every frame is the low byte of the sender's sequence number, counts are 12 bit
// (the boards' ADCs and DACs are 12 bit). A sensor frame needs three CAN frames (flex,
// pressure, time) that the receiver joins by sequence byte; see docs/protocol.md.
#pragma once

#include <cstdint>

#include "softgrip/io/messages.hpp"

namespace softgrip::io {

enum CanId : std::uint32_t {
  kCanVent = 0x001,  ///< highest priority: venting wins arbitration
  kCanError = 0x002,
  kCanHello = 0x010,
  kCanHelloAck = 0x011,
  kCanSensorFlex = 0x100,
  kCanSensorPressure = 0x101,
  kCanSensorTime = 0x102,
  kCanValveCommand = 0x200,
  kCanHeartbeat = 0x300,
};

constexpr std::uint16_t kCanCountMax = 4095;  ///< 12-bit counts on CAN

struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  std::uint8_t data[8] = {};
};

/// Maps m onto CAN frames (out must hold 3). Returns the number of frames, or 0 if m is not
/// representable (a count above 4095).
int toCanFrames(const Message& m, CanFrame* out);

/// Joins received CAN frames into messages; 8-bit sequence bytes are unwrapped to 16 bit.
class CanAssembler {
 public:
  enum class Result { Incomplete, Message, Rejected };
  Result feed(const CanFrame& f, Message& out);
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t accepted() const { return accepted_; }

 private:
  std::uint16_t unwrap(std::uint8_t s);
  Result reject() { ++rejected_; return Result::Rejected; }
  SensorFrame partial_{};
  int have_ = 0;  // bit 0 flex, bit 1 pressure
  std::uint8_t partial_seq_ = 0;
  std::uint16_t last_seq_ = 0;
  bool seen_ = false;
  std::uint64_t rejected_ = 0, accepted_ = 0;
};

}  // namespace softgrip::io
