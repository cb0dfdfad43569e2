// The UDP tip stream (docs/protocol.md, "Tip stream"): one fixed 36-byte little-endian
// datagram per fingertip per camera frame, sent by `softgrip track` (or any tracker) to the
// controller host. A datagram is accepted only if its size, CRC-32, version and every field
// check out; a tip the tracker could not see travels as status Lost/Rejected with NaN
// coordinates, so a receiver can never read a stale position out of it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace softgrip::io {

constexpr std::uint8_t kTipStreamVersion = 1;
constexpr std::size_t kTipDatagramSize = 36;
constexpr int kTipFingers = 8;                      ///< finger ids 0..7 (a hand of up to 8 fingers)
constexpr std::uint16_t kTipNoQuality = 0xFFFF;     ///< quality of a tip that was not measured
constexpr std::uint32_t kTipNanBits = 0x7FC00000u;  ///< the one NaN an invalid tip carries

enum class TipStatus : std::uint8_t {
  Valid = 0,     ///< marker found and passed the shape gate: x, y are a measurement
  Lost = 1,      ///< marker not found in this frame (occluded, out of view, blurred)
  Rejected = 2,  ///< a marker was found but failed the tracker's size/shape gate
};

struct TipSample {
  std::uint8_t finger = 0;
  TipStatus status = TipStatus::Lost;
  std::uint32_t seq = 0;              ///< camera frame number; both tips of a frame share it
  std::uint64_t capture_time_us = 0;  ///< CLOCK_MONOTONIC of the tracker host at frame capture
  std::uint32_t latency_us = 0;       ///< capture -> this datagram encoded, on the same clock
  float x = 0.0f, y = 0.0f;           ///< tip [m] in the calibration's plane frame
  std::uint16_t quality_um = kTipNoQuality;  ///< RMS marker-corner misfit [um] (lower is better)
  bool valid() const { return status == TipStatus::Valid; }
};

/// Writes the datagram of s into out (kTipDatagramSize bytes) and returns its size, or 0 if
/// s cannot be sent: finger >= kTipFingers, status out of range, or a Valid tip with a
/// non-finite coordinate. A tip that is not Valid is written with NaN x, y and
/// kTipNoQuality whatever s holds. `version` only serves tests of the version check.
std::size_t encodeTipDatagram(const TipSample& s, std::uint8_t* out,
                              std::uint8_t version = kTipStreamVersion);

/// Why a datagram was refused, checked in this order.
enum class TipReject : int { None = 0, BadLength, BadCrc, ForeignVersion, BadField, Count };
const char* tipRejectName(TipReject r);

/// Decodes one received datagram of n bytes. Never reads past n. On None, out holds the
/// sample; on ForeignVersion (CRC valid), `version` holds the datagram's version byte.
TipReject decodeTipDatagram(const std::uint8_t* in, std::size_t n, TipSample& out, int& version);

}  // namespace softgrip::io
