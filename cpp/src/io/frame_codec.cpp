// The wire codec is the board firmware's (firmware/core/sg_codec.c); this file only converts
// between the C++ messages (std::variant) and its C struct.
#include "softgrip/io/frame_codec.hpp"

#include <algorithm>

namespace softgrip::io {

namespace {
template <class... F> struct Overload : F... { using F::operator()...; };
template <class... F> Overload(F...) -> Overload<F...>;

template <class Array>
void copyCounts(const Counts& from, Array& to) {
  std::copy(from.begin(), from.end(), to);
}
void copyCounts(const std::uint16_t* from, Counts& to) { std::copy(from, from + kMaxChannels, to.begin()); }
}  // namespace

sg_msg toC(const Message& msg) {
  sg_msg c;  // (only the fields of msg's type are written and read)
  c.seq = msg.seq;
  c.type = static_cast<std::uint8_t>(typeOf(msg.payload));
  std::visit(Overload{
                 [&](const Hello& m) { c.u.hello = {m.version, m.flags}; },
                 [&](const HelloAck& m) {
                   c.u.hello_ack = {m.version, m.n_flex, m.n_pressure, m.n_valves, m.sample_rate_hz, {}};
                   std::copy(m.target.begin(), m.target.end(), c.u.hello_ack.target);
                 },
                 [&](const SensorFrame& m) {
                   c.u.sensor.board_time_us = m.board_time_us;
                   c.u.sensor.status = m.status;
                   c.u.sensor.channels = m.channels;
                   copyCounts(m.flex, c.u.sensor.flex);
                   copyCounts(m.pressure, c.u.sensor.pressure);
                 },
                 [&](const ValveCommand& m) {
                   c.u.valve.channels = m.channels;
                   copyCounts(m.valve, c.u.valve.valve);
                 },
                 [&](const Vent&) {},
                 [&](const Heartbeat& m) { c.u.heartbeat = {m.time_us, static_cast<std::uint8_t>(m.state), m.error_count}; },
                 [&](const ErrorReport& m) { c.u.error = {m.code, m.detail}; },
             },
             msg.payload);
  return c;
}

void fromC(const sg_msg& c, Message& out) {
  out.seq = c.seq;
  switch (c.type) {
    case SG_HELLO: out.payload = Hello{c.u.hello.version, c.u.hello.flags}; return;
    case SG_HELLO_ACK: {
      auto& m = out.payload.emplace<HelloAck>();
      m.version = c.u.hello_ack.version;
      m.n_flex = c.u.hello_ack.n_flex, m.n_pressure = c.u.hello_ack.n_pressure, m.n_valves = c.u.hello_ack.n_valves;
      m.sample_rate_hz = c.u.hello_ack.sample_rate_hz;
      std::copy(std::begin(c.u.hello_ack.target), std::end(c.u.hello_ack.target), m.target.begin());
      return;
    }
    case SG_SENSOR_FRAME: {  // filled in place: this runs once per received frame
      auto& m = out.payload.emplace<SensorFrame>();
      m.board_time_us = c.u.sensor.board_time_us;
      m.status = c.u.sensor.status;
      m.channels = c.u.sensor.channels;
      copyCounts(c.u.sensor.flex, m.flex);
      copyCounts(c.u.sensor.pressure, m.pressure);
      return;
    }
    case SG_VALVE_COMMAND: {
      auto& m = out.payload.emplace<ValveCommand>();
      m.channels = c.u.valve.channels;
      copyCounts(c.u.valve.valve, m.valve);
      return;
    }
    case SG_HEARTBEAT:
      out.payload = Heartbeat{c.u.heartbeat.time_us, static_cast<BoardState>(c.u.heartbeat.state), c.u.heartbeat.error_count};
      return;
    case SG_ERROR: out.payload = ErrorReport{c.u.error.code, c.u.error.detail}; return;
    default: out.payload = Vent{}; return;  // (the C codec decodes no other type)
  }
}

bool encodable(const Payload& p) {
  const sg_msg c = toC(Message{0, p});
  return sg_encodable(&c) != 0;
}

std::size_t encodePayload(const Payload& p, std::uint8_t* out) {
  const sg_msg c = toC(Message{0, p});
  return sg_encode_payload(&c, out);
}

bool decodePayload(std::uint8_t type, const std::uint8_t* in, std::size_t n, Payload& out) {
  sg_msg c;
  if (sg_decode_payload(type, in, n, &c) != SG_OK) return false;
  Message m;
  fromC(c, m);
  out = m.payload;
  return true;
}

std::size_t encodeFrame(const Message& m, std::uint8_t* out, std::uint8_t version) {
  if (const auto* f = std::get_if<SensorFrame>(&m.payload)) {  // the hot path: no copy into the C struct
    if (f->channels < 1 || f->channels > kMaxChannels) return 0;
    std::uint8_t pkt[kMaxPacket];
    const std::size_t len = sg_encode_sensor_payload(f->board_time_us, f->status, f->channels, f->flex.data(),
                                                     f->pressure.data(), pkt + kHeaderSize);
    return sg_seal_frame(pkt, version, SG_SENSOR_FRAME, m.seq, len, out);
  }
  const sg_msg c = toC(m);
  return sg_encode_frame(&c, out, version);
}

const char* rejectName(Reject r) { return sg_reject_name(static_cast<sg_reject>(r)); }

Reject decodePacket(const std::uint8_t* pkt, std::size_t n, Message& out, int& version) {
  sg_msg c;
  const sg_reject r = sg_decode_packet(pkt, n, &c, &version);
  if (r == SG_OK && version == kProtocolVersion) fromC(c, out);
  return static_cast<Reject>(r);
}

FrameDecoder::Result FrameDecoder::reject(Reject r) {
  ++stats_.frames_rejected;
  ++stats_.by_reason[static_cast<int>(r)];
  return Result::Rejected;
}

FrameDecoder::Result FrameDecoder::feed(std::uint8_t byte, Message& out) {
  sg_msg c;
  switch (sg_decoder_feed(&dec_, byte, &c)) {
    case SG_FEED_INCOMPLETE: return Result::Incomplete;
    case SG_FEED_REJECTED: return reject(static_cast<Reject>(dec_.last_reject));
    case SG_FEED_FOREIGN_VERSION:
      ++stats_.version_mismatches;
      stats_.last_foreign_version = dec_.last_version;
      return Result::ForeignVersion;
    case SG_FEED_MESSAGE: break;
  }
  ++stats_.frames_ok;
  fromC(c, out);
  return Result::Message;
}

}  // namespace softgrip::io
