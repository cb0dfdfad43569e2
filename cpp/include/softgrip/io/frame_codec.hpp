// Serial framing of the wire protocol (docs/protocol.md, "Serial framing"):
//   packet = version u8 | type u8 | seq u16 | len u8 | payload[len] | crc32 u32   (little endian)
//   frame  = COBS(packet) | 0x00
// The decoder never trusts the length field: a packet is accepted only if its decoded size,
// its len byte and the size its type (and, for SensorFrame and ValveCommand, its channel
// count) implies all agree and the CRC matches.
// The codec is the board firmware's (firmware/core/sg_codec.c, C11): these functions convert
// between the C++ messages and its C struct, so host and board cannot drift apart.
#pragma once

#include <cstddef>
#include <cstdint>

#include "softgrip/io/cobs.hpp"
#include "softgrip/io/messages.hpp"
#include "sg_codec.h"

namespace softgrip::io {

constexpr std::size_t kHeaderSize = 5;
constexpr std::size_t kCrcSize = 4;
/// The longest payload: a SensorFrame of kMaxChannels channels (7 + 4 x 16 = 71 bytes).
constexpr std::size_t kMaxPayload = kSensorFrameFixed + 4 * kMaxChannels;
constexpr std::size_t kMaxPacket = kHeaderSize + kMaxPayload + kCrcSize;
constexpr std::size_t kMaxFrame = cobsMaxEncodedSize(kMaxPacket) + 1;
static_assert(kMaxFrame == SG_MAX_FRAME && kMaxPacket == SG_MAX_PACKET && kMaxChannels == SG_MAX_CHANNELS &&
                  kProtocolVersion == SG_PROTOCOL_VERSION && kMaxTarget == SG_MAX_TARGET,
              "the C++ protocol constants are the C codec's");

/// Whether p can be sent: a SensorFrame or ValveCommand carries 1..kMaxChannels channels, a
/// HelloAck a target HelloAck::setTarget accepts.
bool encodable(const Payload& p);
/// Writes the little-endian payload of p (encodable) into out (capacity >= kMaxPayload);
/// returns its size.
std::size_t encodePayload(const Payload& p, std::uint8_t* out);
/// Parses a payload of the given type; false if the type is unknown or the size is wrong.
bool decodePayload(std::uint8_t type, const std::uint8_t* in, std::size_t n, Payload& out);

/// Encodes one message as a complete frame (COBS + trailing 0x00) into out (>= kMaxFrame
/// bytes); returns its size, 0 if the message is not encodable.
/// `version` is only for tests of the version check (a real sender uses kProtocolVersion).
std::size_t encodeFrame(const Message& m, std::uint8_t* out, std::uint8_t version = kProtocolVersion);

/// Why a frame was rejected; counted per reason (the C codec's enum sg_reject, same order).
enum class Reject : int { None = 0, Overlong, BadCobs, TooShort, BadCrc, UnknownType, BadLength, BadField, Count };
static_assert(static_cast<int>(Reject::Count) == SG_REJECT_COUNT && static_cast<int>(Reject::BadField) == SG_BAD_FIELD,
              "Reject mirrors enum sg_reject");
/// The C codec's message struct of m (m's type, seq and payload).
sg_msg toC(const Message& m);
/// The C++ message of a C message (its type known), written into `out`.
void fromC(const sg_msg& m, Message& out);
const char* rejectName(Reject r);

struct DecoderStats {
  std::uint64_t frames_ok = 0;
  std::uint64_t frames_rejected = 0;                     ///< sum of by_reason
  std::uint64_t by_reason[static_cast<int>(Reject::Count)] = {};
  std::uint64_t version_mismatches = 0;                   ///< well-formed frames of another version
  int last_foreign_version = -1;
};

/// Streaming decoder: feed bytes as they arrive; every 0x00 ends a frame. No allocation.
class FrameDecoder {
 public:
  enum class Result { Incomplete, Message, Rejected, ForeignVersion };
  FrameDecoder() { sg_decoder_init(&dec_); }
  /// Feeds one byte. On Message, `out` holds the decoded message; on ForeignVersion,
  /// stats().last_foreign_version holds the version byte of the (CRC-valid) frame.
  Result feed(std::uint8_t byte, Message& out);
  const DecoderStats& stats() const { return stats_; }
  void resetStats() { stats_ = DecoderStats{}; }

 private:
  Result reject(Reject r);
  sg_decoder dec_;
  DecoderStats stats_;
};

/// Decodes one complete packet (already COBS-decoded). Returns Reject::None on success;
/// sets `version` to the packet's version byte whenever the CRC matched.
Reject decodePacket(const std::uint8_t* pkt, std::size_t n, Message& out, int& version);

}  // namespace softgrip::io
