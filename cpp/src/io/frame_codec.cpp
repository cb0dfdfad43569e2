#include "softgrip/io/frame_codec.hpp"

#include "softgrip/io/byte_order.hpp"
#include "softgrip/io/crc32.hpp"

namespace softgrip::io {

namespace {
template <class... F> struct Overload : F... { using F::operator()...; };
template <class... F> Overload(F...) -> Overload<F...>;

bool validChannels(int n) { return n >= 1 && n <= kMaxChannels; }
void putCounts(std::uint8_t* p, const Counts& c, int n) {
  for (int i = 0; i < n; ++i) putU16(p + 2 * i, c[i]);
}
void getCounts(const std::uint8_t* p, Counts& c, int n) {
  c.fill(0);
  for (int i = 0; i < n; ++i) c[i] = getU16(p + 2 * i);
}
bool isVariable(std::uint8_t type) {
  return type == static_cast<std::uint8_t>(MsgType::SensorFrame) ||
         type == static_cast<std::uint8_t>(MsgType::ValveCommand);
}
// Where a variable-size payload says how many channels it carries (its last fixed byte).
std::size_t channelsOffset(std::uint8_t type) {
  return (type == static_cast<std::uint8_t>(MsgType::SensorFrame) ? kSensorFrameFixed : kValveCommandFixed) - 1;
}
// Whether n received payload bytes are the size the type implies (for SensorFrame and
// ValveCommand: the size their channel count implies; the count is read only if received).
Reject checkSize(std::uint8_t type, const std::uint8_t* p, std::size_t n) {
  if (payloadSize(type, 0) == 0 && static_cast<MsgType>(type) != MsgType::Vent) return Reject::UnknownType;
  if (!isVariable(type)) return n == payloadSize(type, 0) ? Reject::None : Reject::BadLength;
  if (n <= channelsOffset(type)) return Reject::BadLength;  // not even the count arrived
  const int channels = p[channelsOffset(type)];
  if (!validChannels(channels)) return Reject::BadField;
  return n == payloadSize(type, channels) ? Reject::None : Reject::BadLength;
}
}  // namespace

bool encodable(const Payload& p) {
  if (const auto* f = std::get_if<SensorFrame>(&p)) return validChannels(f->channels);
  if (const auto* v = std::get_if<ValveCommand>(&p)) return validChannels(v->channels);
  return true;
}

std::size_t encodePayload(const Payload& payload, std::uint8_t* p) {
  return std::visit(Overload{
                        [&](const Hello& m) -> std::size_t {
                          putU16(p, m.version);
                          putU16(p + 2, m.flags);
                          return 4;
                        },
                        [&](const HelloAck& m) -> std::size_t {
                          putU16(p, m.version);
                          p[2] = m.n_flex;
                          p[3] = m.n_pressure;
                          p[4] = m.n_valves;
                          p[5] = 0;
                          putU16(p + 6, m.sample_rate_hz);
                          return 8;
                        },
                        [&](const SensorFrame& m) -> std::size_t {
                          const int n = m.channels;
                          putU32(p, m.board_time_us);
                          putU16(p + 4, m.status);
                          p[6] = m.channels;
                          putCounts(p + kSensorFrameFixed, m.flex, n);
                          putCounts(p + kSensorFrameFixed + 2 * n, m.pressure, n);
                          return kSensorFrameFixed + 4 * static_cast<std::size_t>(n);
                        },
                        [&](const ValveCommand& m) -> std::size_t {
                          p[0] = m.channels;
                          putCounts(p + kValveCommandFixed, m.valve, m.channels);
                          return kValveCommandFixed + 2 * static_cast<std::size_t>(m.channels);
                        },
                        [&](const Vent&) -> std::size_t { return 0; },
                        [&](const Heartbeat& m) -> std::size_t {
                          putU32(p, m.time_us);
                          p[4] = static_cast<std::uint8_t>(m.state);
                          p[5] = m.error_count;
                          return 6;
                        },
                        [&](const ErrorReport& m) -> std::size_t {
                          putU16(p, m.code);
                          putU16(p + 2, m.detail);
                          return 4;
                        },
                    },
                    payload);
}

bool decodePayload(std::uint8_t type, const std::uint8_t* p, std::size_t n, Payload& out) {
  if (checkSize(type, p, n) != Reject::None) return false;
  switch (static_cast<MsgType>(type)) {
    case MsgType::Hello: out = Hello{getU16(p), getU16(p + 2)}; return true;
    case MsgType::HelloAck: {
      if (p[5] != 0) return false;  // reserved must be zero
      for (int k = 2; k <= 4; ++k)  // a board serves 1..kMaxChannels of each kind
        if (!validChannels(p[k])) return false;
      HelloAck m;
      m.version = getU16(p);
      m.n_flex = p[2];
      m.n_pressure = p[3];
      m.n_valves = p[4];
      m.sample_rate_hz = getU16(p + 6);
      out = m;
      return true;
    }
    case MsgType::SensorFrame: {
      SensorFrame m;
      m.board_time_us = getU32(p);
      m.status = getU16(p + 4);
      m.channels = p[6];
      getCounts(p + kSensorFrameFixed, m.flex, m.channels);
      getCounts(p + kSensorFrameFixed + 2 * m.channels, m.pressure, m.channels);
      if (m.status & ~kStatusDefined) return false;  // reserved status bits must be zero
      out = m;
      return true;
    }
    case MsgType::ValveCommand: {
      ValveCommand m;
      m.channels = p[0];
      getCounts(p + kValveCommandFixed, m.valve, m.channels);
      out = m;
      return true;
    }
    case MsgType::Vent: out = Vent{}; return true;
    case MsgType::Heartbeat: {
      if (p[4] > static_cast<std::uint8_t>(BoardState::Fault)) return false;
      out = Heartbeat{getU32(p), static_cast<BoardState>(p[4]), p[5]};
      return true;
    }
    case MsgType::Error: out = ErrorReport{getU16(p), getU16(p + 2)}; return true;
  }
  return false;
}

std::size_t encodeFrame(const Message& m, std::uint8_t* out, std::uint8_t version) {
  if (!encodable(m.payload)) return 0;
  std::uint8_t pkt[kMaxPacket];
  pkt[0] = version;
  pkt[1] = static_cast<std::uint8_t>(typeOf(m.payload));
  putU16(pkt + 2, m.seq);
  const std::size_t len = encodePayload(m.payload, pkt + kHeaderSize);
  pkt[4] = static_cast<std::uint8_t>(len);
  putU32(pkt + kHeaderSize + len, crc32(pkt, kHeaderSize + len));
  const std::size_t n = cobsEncode(pkt, kHeaderSize + len + kCrcSize, out, kMaxFrame - 1);
  out[n] = 0;
  return n + 1;
}

const char* rejectName(Reject r) {
  switch (r) {
    case Reject::None: return "none";
    case Reject::Overlong: return "overlong";
    case Reject::BadCobs: return "bad COBS";
    case Reject::TooShort: return "too short";
    case Reject::BadCrc: return "bad CRC";
    case Reject::UnknownType: return "unknown type";
    case Reject::BadLength: return "bad length";
    case Reject::BadField: return "bad field";
    case Reject::Count: break;
  }
  return "?";
}

Reject decodePacket(const std::uint8_t* pkt, std::size_t n, Message& out, int& version) {
  version = -1;
  if (n < kHeaderSize + kCrcSize) return Reject::TooShort;
  const std::size_t body = n - kCrcSize;
  if (crc32(pkt, body) != getU32(pkt + body)) return Reject::BadCrc;
  version = pkt[0];
  if (pkt[0] != kProtocolVersion) return Reject::None;  // caller checks `version`
  const std::uint8_t type = pkt[1];
  const std::size_t len = pkt[4];
  if (payloadSize(type, 0) == 0 && static_cast<MsgType>(type) != MsgType::Vent) return Reject::UnknownType;
  // The length byte is only a cross-check: it must agree with the bytes actually received
  // and with the size the type (and its channel count, read from the received bytes) implies.
  if (len != body - kHeaderSize) return Reject::BadLength;
  if (const Reject r = checkSize(type, pkt + kHeaderSize, len); r != Reject::None) return r;
  if (!decodePayload(type, pkt + kHeaderSize, len, out.payload)) return Reject::BadField;
  out.seq = getU16(pkt + 2);
  return Reject::None;
}

FrameDecoder::Result FrameDecoder::reject(Reject r) {
  ++stats_.frames_rejected;
  ++stats_.by_reason[static_cast<int>(r)];
  return Result::Rejected;
}

FrameDecoder::Result FrameDecoder::feed(std::uint8_t byte, Message& out) {
  if (byte != 0) {
    if (n_ < sizeof(buf_)) {
      buf_[n_++] = byte;
    } else {
      overflow_ = true;  // keep swallowing until the delimiter, then reject the whole frame
    }
    return Result::Incomplete;
  }
  if (n_ == 0 && !overflow_) return Result::Incomplete;  // idle delimiters are allowed
  return finish(out);
}

FrameDecoder::Result FrameDecoder::finish(Message& out) {
  const std::size_t n = n_;
  const bool overflow = overflow_;
  n_ = 0;
  overflow_ = false;
  if (overflow) return reject(Reject::Overlong);
  std::uint8_t pkt[kMaxFrame];
  const long m = cobsDecode(buf_, n, pkt, sizeof(pkt));
  if (m < 0) return reject(Reject::BadCobs);
  int version = -1;
  Message msg;
  const Reject r = decodePacket(pkt, static_cast<std::size_t>(m), msg, version);
  if (r != Reject::None) return reject(r);
  if (version != kProtocolVersion) {
    ++stats_.version_mismatches;
    stats_.last_foreign_version = version;
    return Result::ForeignVersion;
  }
  ++stats_.frames_ok;
  out = msg;
  return Result::Message;
}

}  // namespace softgrip::io
