#include "softgrip/io/tip_datagram.hpp"

#include <cmath>
#include <cstring>

#include "softgrip/io/byte_order.hpp"
#include "softgrip/io/crc32.hpp"

namespace softgrip::io {
namespace {

// Field offsets of the fixed layout (docs/protocol.md, "Tip stream").
constexpr std::size_t kVersion = 0, kFinger = 1, kStatus = 2, kReserved8 = 3, kSeq = 4,
                      kCapture = 8, kLatency = 16, kX = 20, kY = 24, kQuality = 28,
                      kReserved16 = 30, kCrc = 32;

std::uint32_t floatBits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
float bitsFloat(std::uint32_t u) {
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}
void putU64(std::uint8_t* p, std::uint64_t v) {
  putU32(p, static_cast<std::uint32_t>(v));
  putU32(p + 4, static_cast<std::uint32_t>(v >> 32));
}
std::uint64_t getU64(const std::uint8_t* p) {
  return static_cast<std::uint64_t>(getU32(p)) | (static_cast<std::uint64_t>(getU32(p + 4)) << 32);
}

}  // namespace

std::size_t encodeTipDatagram(const TipSample& s, std::uint8_t* out, std::uint8_t version) {
  const auto status = static_cast<std::uint8_t>(s.status);
  if (s.finger >= kTipFingers || status > static_cast<std::uint8_t>(TipStatus::Rejected)) return 0;
  if (s.valid() && !(std::isfinite(s.x) && std::isfinite(s.y))) return 0;
  out[kVersion] = version;
  out[kFinger] = s.finger;
  out[kStatus] = status;
  out[kReserved8] = 0;
  putU32(out + kSeq, s.seq);
  putU64(out + kCapture, s.capture_time_us);
  putU32(out + kLatency, s.latency_us);
  // An unmeasured tip carries no number a receiver could mistake for a position.
  putU32(out + kX, s.valid() ? floatBits(s.x) : kTipNanBits);
  putU32(out + kY, s.valid() ? floatBits(s.y) : kTipNanBits);
  putU16(out + kQuality, s.valid() ? s.quality_um : kTipNoQuality);
  putU16(out + kReserved16, 0);
  putU32(out + kCrc, crc32(out, kCrc));
  return kTipDatagramSize;
}

const char* tipRejectName(TipReject r) {
  switch (r) {
    case TipReject::None: return "ok";
    case TipReject::BadLength: return "bad length";
    case TipReject::BadCrc: return "bad CRC";
    case TipReject::ForeignVersion: return "foreign version";
    case TipReject::BadField: return "bad field";
    case TipReject::Count: break;
  }
  return "?";
}

TipReject decodeTipDatagram(const std::uint8_t* in, std::size_t n, TipSample& out, int& version) {
  if (n != kTipDatagramSize) return TipReject::BadLength;
  if (crc32(in, kCrc) != getU32(in + kCrc)) return TipReject::BadCrc;
  version = in[kVersion];
  if (version != kTipStreamVersion) return TipReject::ForeignVersion;
  const std::uint8_t status = in[kStatus];
  const std::uint32_t xb = getU32(in + kX), yb = getU32(in + kY);
  const std::uint16_t quality = getU16(in + kQuality);
  if (in[kFinger] >= kTipFingers || status > static_cast<std::uint8_t>(TipStatus::Rejected) ||
      in[kReserved8] != 0 || getU16(in + kReserved16) != 0)
    return TipReject::BadField;
  if (status == static_cast<std::uint8_t>(TipStatus::Valid)) {
    if (!std::isfinite(bitsFloat(xb)) || !std::isfinite(bitsFloat(yb))) return TipReject::BadField;
  } else if (xb != kTipNanBits || yb != kTipNanBits || quality != kTipNoQuality) {
    return TipReject::BadField;  // an invalid tip must not carry a position
  }
  out.finger = in[kFinger];
  out.status = static_cast<TipStatus>(status);
  out.seq = getU32(in + kSeq);
  out.capture_time_us = getU64(in + kCapture);
  out.latency_us = getU32(in + kLatency);
  out.x = bitsFloat(xb);
  out.y = bitsFloat(yb);
  out.quality_um = quality;
  return TipReject::None;
}

}  // namespace softgrip::io
