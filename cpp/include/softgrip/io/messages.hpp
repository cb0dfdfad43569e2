// The messages of the softgrip wire protocol (docs/protocol.md), independent of framing.
// A board serves up to kMaxChannels flex, pressure and valve channels (a hand of K fingers
// of n segments, K x n <= 16, finger-major: finger 1 segment 1..n, finger 2 segment 1..n,
// ...). On the wire a SensorFrame or ValveCommand carries its channel count and only that
// many counts; in memory every message is fixed-size (an array of kMaxChannels plus the
// count) so the rig loop never allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

namespace softgrip::io {

/// Protocol version spoken by this build. Bump on any layout change (docs/protocol.md).
constexpr std::uint8_t kProtocolVersion = 3;
constexpr int kMaxChannels = 16;     ///< most flex, pressure or valve channels a board may serve
constexpr int kDefaultChannels = 4;  ///< a board of two fingers of two segments (the virtual rig's default)
constexpr int kMaxTarget = 24;       ///< longest build-target name a HelloAck carries

/// Counts of every channel; a message uses the first `channels` entries, the rest stay 0.
using Counts = std::array<std::uint16_t, kMaxChannels>;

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
  /// Channels the board serves, each 1..kMaxChannels.
  std::uint8_t n_flex = kDefaultChannels, n_pressure = kDefaultChannels, n_valves = kDefaultChannels;
  std::uint16_t sample_rate_hz = 1000;
  /// The board's build target (e.g. "lm3s6965evb"), NUL-terminated: up to kMaxTarget
  /// printable ASCII characters without a space; empty for a board that does not say.
  std::array<char, kMaxTarget + 1> target{};

  std::string_view targetName() const { return target.data(); }
  /// Sets the target; false (target unchanged) for a name a HelloAck cannot carry.
  bool setTarget(std::string_view name) {
    if (name.size() > static_cast<std::size_t>(kMaxTarget)) return false;
    for (char ch : name)
      if (ch <= 0x20 || ch > 0x7E) return false;
    target.fill(0);
    name.copy(target.data(), name.size());
    return true;
  }
};
/// Status bits of a sensor frame.
enum SensorStatus : std::uint16_t {
  kSensorOk = 0,
  kAdcOverrun = 1u << 0,    ///< the board missed an ADC conversion
  kValvesVented = 1u << 1,  ///< the board has vented (own watchdog or Vent received)
  kReadingInvalid = 1u << 2,  ///< a reading could not be converted (sensor failed, NaN)
  kStatusDefined = 0x7u,      ///< bits 3-15 are reserved (0): a frame with one set is refused
};
struct SensorFrame {
  std::uint32_t board_time_us = 0;  ///< board clock, wraps after 71 min
  std::uint8_t channels = kDefaultChannels;  ///< flex and pressure channels carried, 1..kMaxChannels
  Counts flex{};                    ///< raw ADC counts of the flex amplifiers
  Counts pressure{};                ///< raw ADC counts of the pressure sensors
  std::uint16_t status = 0;         ///< SensorStatus bits
};
struct ValveCommand {
  std::uint8_t channels = kDefaultChannels;  ///< valve channels carried, 1..kMaxChannels
  Counts valve{};                            ///< valve set-points in DAC counts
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
/// Payload size in bytes on the serial link of a message of this type carrying `channels`
/// channels (the fixed types ignore it); 0 if the type is unknown.
std::size_t payloadSize(std::uint8_t type, int channels);
/// The most a payload of this type can be (kMaxChannels channels); 0 if the type is unknown.
std::size_t maxPayloadSize(std::uint8_t type);
/// Payload bytes before the channel counts of a SensorFrame / ValveCommand (header of the payload).
constexpr std::size_t kSensorFrameFixed = 7;   ///< board_time_us u32, status u16, channels u8
constexpr std::size_t kValveCommandFixed = 1;  ///< channels u8
const char* typeName(std::uint8_t type);

bool operator==(const Payload& a, const Payload& b);
inline bool operator==(const Message& a, const Message& b) { return a.seq == b.seq && a.payload == b.payload; }

}  // namespace softgrip::io
