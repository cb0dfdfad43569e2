#include "softgrip/io/can_mapping.hpp"

#include "softgrip/io/byte_order.hpp"

namespace softgrip::io {

namespace {
template <class... F> struct Overload : F... { using F::operator()...; };
template <class... F> Overload(F...) -> Overload<F...>;

// Four 12-bit counts, little-endian bit order (DBC "@1+") from bit 8 to bit 55.
bool pack12(const Counts& c, std::uint8_t* d) {
  std::uint64_t w = 0;
  for (int i = 0; i < kChannels; ++i) {
    if (c[i] > kCanCountMax) return false;
    w |= static_cast<std::uint64_t>(c[i]) << (12 * i);
  }
  for (int b = 0; b < 6; ++b) d[1 + b] = static_cast<std::uint8_t>(w >> (8 * b));
  return true;
}
void unpack12(const std::uint8_t* d, Counts& c) {
  std::uint64_t w = 0;
  for (int b = 0; b < 6; ++b) w |= static_cast<std::uint64_t>(d[1 + b]) << (8 * b);
  for (int i = 0; i < kChannels; ++i) c[i] = static_cast<std::uint16_t>((w >> (12 * i)) & 0xFFFu);
}
CanFrame frame(std::uint32_t id, std::uint8_t dlc, std::uint16_t seq) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  f.data[0] = static_cast<std::uint8_t>(seq);
  return f;
}
}  // namespace

int toCanFrames(const Message& m, CanFrame* out) {
  const std::uint16_t s = m.seq;
  return std::visit(
      Overload{
          [&](const Hello& h) {
            out[0] = frame(kCanHello, 5, s);
            putU16(out[0].data + 1, h.version);
            putU16(out[0].data + 3, h.flags);
            return 1;
          },
          [&](const HelloAck& h) {
            out[0] = frame(kCanHelloAck, 8, s);
            putU16(out[0].data + 1, h.version);
            out[0].data[3] = h.n_flex;
            out[0].data[4] = h.n_pressure;
            out[0].data[5] = h.n_valves;
            putU16(out[0].data + 6, h.sample_rate_hz);
            return 1;
          },
          [&](const SensorFrame& f) {
            out[0] = frame(kCanSensorFlex, 8, s);
            out[1] = frame(kCanSensorPressure, 8, s);
            out[2] = frame(kCanSensorTime, 5, s);
            if (!pack12(f.flex, out[0].data) || !pack12(f.pressure, out[1].data)) return 0;
            out[0].data[7] = static_cast<std::uint8_t>(f.status);
            out[1].data[7] = static_cast<std::uint8_t>(f.status >> 8);
            putU32(out[2].data + 1, f.board_time_us);
            return 3;
          },
          [&](const ValveCommand& v) {
            out[0] = frame(kCanValveCommand, 8, s);
            return pack12(v.valve, out[0].data) ? 1 : 0;
          },
          [&](const Vent&) {
            out[0] = frame(kCanVent, 1, s);
            return 1;
          },
          [&](const Heartbeat& h) {
            out[0] = frame(kCanHeartbeat, 7, s);
            putU32(out[0].data + 1, h.time_us);
            out[0].data[5] = static_cast<std::uint8_t>(h.state);
            out[0].data[6] = h.error_count;
            return 1;
          },
          [&](const ErrorReport& e) {
            out[0] = frame(kCanError, 5, s);
            putU16(out[0].data + 1, e.code);
            putU16(out[0].data + 3, e.detail);
            return 1;
          },
      },
      m.payload);
}

std::uint16_t CanAssembler::unwrap(std::uint8_t s) {
  if (!seen_) {
    seen_ = true;
    last_seq_ = s;
    return s;
  }
  const std::uint8_t d = static_cast<std::uint8_t>(s - static_cast<std::uint8_t>(last_seq_));
  last_seq_ = static_cast<std::uint16_t>(last_seq_ + d);
  return last_seq_;
}

CanAssembler::Result CanAssembler::feed(const CanFrame& f, Message& out) {
  const std::uint8_t* d = f.data;
  auto want = [&](std::uint8_t dlc) { return f.dlc == dlc; };
  switch (f.id) {
    case kCanSensorFlex:
    case kCanSensorPressure: {
      if (!want(8)) return reject();
      if (have_ != 0 && d[0] != partial_seq_) {  // the rest of the previous sample was lost
        have_ = 0;
        ++rejected_;
      }
      partial_seq_ = d[0];
      if (f.id == kCanSensorFlex) {
        unpack12(d, partial_.flex);
        partial_.status = static_cast<std::uint16_t>((partial_.status & 0xFF00u) | d[7]);
        have_ |= 1;
      } else {
        unpack12(d, partial_.pressure);
        partial_.status = static_cast<std::uint16_t>((partial_.status & 0x00FFu) | (d[7] << 8));
        have_ |= 2;
      }
      return Result::Incomplete;
    }
    case kCanSensorTime: {
      if (!want(5) || have_ != 3 || d[0] != partial_seq_) {
        have_ = 0;
        return reject();
      }
      partial_.board_time_us = getU32(d + 1);
      have_ = 0;
      if (partial_.status & ~kStatusDefined) return reject();  // reserved status bits
      out.seq = unwrap(d[0]);
      out.payload = partial_;
      break;
    }
    case kCanHello:
      if (!want(5)) return reject();
      out.payload = Hello{getU16(d + 1), getU16(d + 3)};
      out.seq = unwrap(d[0]);
      break;
    case kCanHelloAck: {
      if (!want(8)) return reject();
      HelloAck h;
      h.version = getU16(d + 1);
      h.n_flex = d[3];
      h.n_pressure = d[4];
      h.n_valves = d[5];
      h.sample_rate_hz = getU16(d + 6);
      out.payload = h;
      out.seq = unwrap(d[0]);
      break;
    }
    case kCanValveCommand: {
      if (!want(8)) return reject();
      ValveCommand v;
      unpack12(d, v.valve);
      out.payload = v;
      out.seq = unwrap(d[0]);
      break;
    }
    case kCanVent:
      if (!want(1)) return reject();
      out.payload = Vent{};
      out.seq = unwrap(d[0]);
      break;
    case kCanHeartbeat:
      if (!want(7) || d[5] > static_cast<std::uint8_t>(BoardState::Fault)) return reject();
      out.payload = Heartbeat{getU32(d + 1), static_cast<BoardState>(d[5]), d[6]};
      out.seq = unwrap(d[0]);
      break;
    case kCanError:
      if (!want(5)) return reject();
      out.payload = ErrorReport{getU16(d + 1), getU16(d + 3)};
      out.seq = unwrap(d[0]);
      break;
    default:
      return Result::Incomplete;  // other nodes on the bus: not ours, not an error
  }
  ++accepted_;
  return Result::Message;
}

}  // namespace softgrip::io
