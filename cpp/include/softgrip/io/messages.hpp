// The messages of the softgrip wire protocol (docs/protocol.md), independent of framing.
// Channel counts are fixed (4 flex, 4 pressure, 4 valves: two fingers of two segments) so
// every layout is fixed-size; a rig that uses fewer channels leaves the rest at zero.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <variant>

namespace softgrip::io {

/// Protocol version spoken by this build. Bump on any layout change (docs/protocol.md).
constexpr std::uint8_t kProtocolVersion = 1;
constexpr int kChannels = 4;  ///< flex sensors, pressure sensors and valves per board

using Counts = std::array<std::uint16_t, kChannels>;

/// Message type codes (byte 1 of every serial packet).
enum class MsgType : std::uint8_t {
  Hello = 0x01,         ///< host -> board: start of the handshake
  HelloAck = 0x02,      ///< board -> host: handshake answer
  SensorFrame = 0x10,   ///< board -> host: one sample of every channel
  ValveCommand = 0x20,  ///< host -> board: valve set-points
  Vent = 0x21,          ///< host -> board: open every chamber to atmosphere now
  Heartbeat = 0x30,     ///< both ways: alive + state
  Error = 0x3F,         ///< board -> host: the board detected a fault
};

struct Hello {
  std::uint16_t version = kProtocolVersion;  ///< the host's protocol version
  std::uint16_t flags = 0;                   ///< reserved, 0
};
struct HelloAck {
  std::uint16_t version = kProtocolVersion;  ///< the board's protocol version
  std::uint8_t n_flex = kChannels, n_pressure = kChannels, n_valves = kChannels;
  std::uint16_t sample_rate_hz = 1000;
};
/// Status bits of a sensor frame.
enum SensorStatus : std::uint16_t {
  kSensorOk = 0,
  kAdcOverrun = 1u << 0,    ///< the board missed an ADC conversion
  kValvesVented = 1u << 1,  ///< the board has vented (own watchdog or Vent received)
  kReadingInvalid = 1u << 2,  ///< a reading could not be converted (sensor failed, NaN)
  kStatusDefined = 0x7u,      ///< bits 3-15 are reserved (0) in version 1: a frame with one set is refused
};
struct SensorFrame {
  std::uint32_t board_time_us = 0;  ///< board clock, wraps after 71 min
  Counts flex{};                    ///< raw ADC counts of the flex amplifiers
  Counts pressure{};                ///< raw ADC counts of the pressure sensors
  std::uint16_t status = 0;         ///< SensorStatus bits
};
struct ValveCommand {
  Counts valve{};  ///< valve set-points in DAC counts
};
struct Vent {};
enum class BoardState : std::uint8_t { Idle = 0, Streaming = 1, Vented = 2, Fault = 3 };
struct Heartbeat {
  std::uint32_t time_us = 0;
  BoardState state = BoardState::Idle;
  std::uint8_t error_count = 0;
};
struct ErrorReport {
  std::uint16_t code = 0;    ///< board-specific error code
  std::uint16_t detail = 0;  ///< e.g. the channel
};

using Payload = std::variant<Hello, HelloAck, SensorFrame, ValveCommand, Vent, Heartbeat, ErrorReport>;

/// One protocol message: its sequence number and its content.
struct Message {
  std::uint16_t seq = 0;  ///< per-sender counter, +1 per message, wraps at 2^16
  Payload payload;
};

MsgType typeOf(const Payload& p);
/// Payload size in bytes of a message type on the serial link (fixed per type); 0 if unknown.
std::size_t payloadSize(std::uint8_t type);
const char* typeName(std::uint8_t type);

bool operator==(const Payload& a, const Payload& b);
inline bool operator==(const Message& a, const Message& b) { return a.seq == b.seq && a.payload == b.payload; }

}  // namespace softgrip::io
