// The protocol's messages on classic CAN (11-bit ids, <= 8 data bytes), packed and unpacked
// from the one CAN table (can_table.hpp; docs/softgrip.dbc is generated from it). CAN has
// its own CRC and framing, so only the content is mapped: byte 0 of every frame is the low
// byte of the sender's sequence number, counts are 12 bit (the boards' ADCs and DACs are 12
// bit), four channels per frame. A sensor frame of n channels is ceil(n/4) flex frames,
// ceil(n/4) pressure frames and a time frame, joined by the receiver by sequence byte; a
// valve command is ceil(n/4) frames. See docs/protocol.md.
#pragma once

#include <cstdint>

#include "softgrip/io/can_table.hpp"
#include "softgrip/io/messages.hpp"

namespace softgrip::io {

/// Most CAN frames of one message: a sensor frame of kMaxChannels channels.
constexpr int kMaxCanFrames = 2 * kCanGroups + 1;

struct CanFrame {
  std::uint32_t id = 0;
  std::uint8_t dlc = 0;
  std::uint8_t data[8] = {};
};

/// Maps m onto CAN frames (out must hold kMaxCanFrames). Returns the number of frames, or 0
/// if m is not representable (a count above 4095, a channel count outside 1..kMaxChannels).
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
  Result sensorPart(const CanFrame& f, bool flex, int group);
  Result sensorTime(const CanFrame& f, Message& out);
  Result valvePart(const CanFrame& f, int group, Message& out);
  Result single(const CanMessageSpec& spec, const CanFrame& f, Message& out);
  SensorFrame partial_{};
  unsigned flex_have_ = 0, pressure_have_ = 0;  // bit g: group g of the partial sample arrived
  std::uint8_t partial_seq_ = 0;
  ValveCommand valve_{};
  int valve_next_ = 0;  // the valve group expected next (0: none started)
  std::uint8_t valve_seq_ = 0;
  std::uint16_t last_seq_ = 0;
  bool seen_ = false;
  std::uint64_t rejected_ = 0, accepted_ = 0;
};

}  // namespace softgrip::io
