#include "softgrip/io/can_mapping.hpp"

namespace softgrip::io {

namespace {
template <class... F> struct Overload : F... { using F::operator()...; };
template <class... F> Overload(F...) -> Overload<F...>;

int groupsOf(int channels) { return (channels + kCanGroupChannels - 1) / kCanGroupChannels; }
bool validChannels(int n) { return n >= 1 && n <= kMaxChannels; }

std::uint64_t word(const CanFrame& f) {
  std::uint64_t w = 0;
  for (int b = 0; b < 8; ++b) w |= static_cast<std::uint64_t>(f.data[b]) << (8 * b);
  return w;
}

// One frame of `spec` with values v[i] for spec.signals[i]; false if a value does not fit.
bool pack(const CanMessageSpec& spec, const std::uint64_t* v, CanFrame& f) {
  std::uint64_t w = 0;
  for (std::size_t i = 0; i < spec.signals.size(); ++i) {
    const CanSignal& s = spec.signals[i];
    if (v[i] > s.max()) return false;
    w |= v[i] << s.start;
  }
  f = CanFrame{};
  f.id = spec.id;
  f.dlc = static_cast<std::uint8_t>(spec.dlc);
  for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>(w >> (8 * b));
  return true;
}
void unpack(const CanMessageSpec& spec, const CanFrame& f, std::uint64_t* v) {
  const std::uint64_t w = word(f);
  for (std::size_t i = 0; i < spec.signals.size(); ++i) v[i] = (w >> spec.signals[i].start) & spec.signals[i].max();
}
const CanMessageSpec& spec(std::uint32_t id) { return *canMessage(id); }

// Counts of group g (channels beyond `channels` are sent as 0) into v[from..from+3].
void groupValues(const Counts& c, int g, int channels, std::uint64_t* v) {
  for (int i = 0; i < kCanGroupChannels; ++i) {
    const int ch = kCanGroupChannels * g + i;
    v[i] = ch < channels ? c[ch] : 0;
  }
}
// Back into c; false if a channel beyond `channels` is not 0 (a board that miscounts).
bool fromGroup(const std::uint64_t* v, int g, int channels, Counts& c) {
  for (int i = 0; i < kCanGroupChannels; ++i) {
    const int ch = kCanGroupChannels * g + i;
    if (ch < channels) c[ch] = static_cast<std::uint16_t>(v[i]);
    else if (v[i] != 0) return false;
  }
  return true;
}

int sensorFrames(const SensorFrame& s, std::uint16_t seq, CanFrame* out) {
  if (!validChannels(s.channels)) return 0;
  const int groups = groupsOf(s.channels);
  std::uint64_t v[kMaxCanSignals] = {seq & 0xFFu};
  int n = 0;
  for (int g = 0; g < groups; ++g) {
    groupValues(s.flex, g, s.channels, v + 1);
    if (!pack(spec(kCanSensorFlex + g), v, out[n++])) return 0;
  }
  for (int g = 0; g < groups; ++g) {
    groupValues(s.pressure, g, s.channels, v + 1);
    if (!pack(spec(kCanSensorPressure + g), v, out[n++])) return 0;
  }
  const std::uint64_t t[] = {seq & 0xFFu, s.board_time_us, s.status, s.channels};
  return pack(spec(kCanSensorTime), t, out[n++]) ? n : 0;
}

int valveFrames(const ValveCommand& c, std::uint16_t seq, CanFrame* out) {
  if (!validChannels(c.channels)) return 0;
  std::uint64_t v[kMaxCanSignals] = {seq & 0xFFu, c.channels};
  for (int g = 0; g < groupsOf(c.channels); ++g) {
    groupValues(c.valve, g, c.channels, v + 2);
    if (!pack(spec(kCanValveCommand + g), v, out[g])) return 0;
  }
  return groupsOf(c.channels);
}
}  // namespace

int toCanFrames(const Message& m, CanFrame* out) {
  const std::uint64_t s = m.seq & 0xFFu;
  auto one = [&](std::uint32_t id, std::initializer_list<std::uint64_t> v) { return pack(spec(id), v.begin(), out[0]) ? 1 : 0; };
  return std::visit(
      Overload{
          [&](const Hello& h) { return one(kCanHello, {s, h.version, h.flags}); },
          [&](const HelloAck& h) {
            return one(kCanHelloAck, {s, h.version, h.n_flex, h.n_pressure, h.n_valves, h.sample_rate_hz});
          },
          [&](const SensorFrame& f) { return sensorFrames(f, m.seq, out); },
          [&](const ValveCommand& v) { return valveFrames(v, m.seq, out); },
          [&](const Vent&) { return one(kCanVent, {s}); },
          [&](const Heartbeat& h) {
            return one(kCanHeartbeat, {s, h.time_us, static_cast<std::uint64_t>(h.state), h.error_count});
          },
          [&](const ErrorReport& e) { return one(kCanError, {s, e.code, e.detail}); },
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

CanAssembler::Result CanAssembler::sensorPart(const CanFrame& f, bool flex, int group) {
  if ((flex_have_ | pressure_have_) != 0 && f.data[0] != partial_seq_) {  // the rest of the previous sample was lost
    flex_have_ = pressure_have_ = 0;
    ++rejected_;
  }
  if ((flex_have_ | pressure_have_) == 0) partial_ = SensorFrame{};
  partial_seq_ = f.data[0];
  std::uint64_t v[kMaxCanSignals];
  unpack(spec(f.id), f, v);
  Counts& c = flex ? partial_.flex : partial_.pressure;
  for (int i = 0; i < kCanGroupChannels; ++i) c[kCanGroupChannels * group + i] = static_cast<std::uint16_t>(v[1 + i]);
  (flex ? flex_have_ : pressure_have_) |= 1u << group;
  return Result::Incomplete;
}

// The time frame completes a sample: every group its channel count needs must have arrived
// with the same seq, and no other.
CanAssembler::Result CanAssembler::sensorTime(const CanFrame& f, Message& out) {
  std::uint64_t v[kMaxCanSignals];
  unpack(spec(kCanSensorTime), f, v);
  const unsigned flex = flex_have_, pressure = pressure_have_;
  flex_have_ = pressure_have_ = 0;
  const int channels = static_cast<int>(v[3]);
  if (!validChannels(channels) || f.data[0] != partial_seq_) return reject();
  const unsigned all = (1u << groupsOf(channels)) - 1;
  if (flex != all || pressure != all) return reject();
  SensorFrame s = partial_;
  s.channels = static_cast<std::uint8_t>(channels);
  s.board_time_us = static_cast<std::uint32_t>(v[1]);
  s.status = static_cast<std::uint16_t>(v[2]);
  if (s.status & ~kStatusDefined) return reject();  // reserved status bits
  for (int ch = channels; ch < kMaxChannels; ++ch) {  // counts beyond the channel count must be 0
    if (s.flex[ch] != 0 || s.pressure[ch] != 0) return reject();
  }
  out.seq = unwrap(f.data[0]);
  out.payload = s;
  return Result::Message;
}

// Valve groups arrive in order 0, 1, ... with the same seq and channel count; the last completes it.
CanAssembler::Result CanAssembler::valvePart(const CanFrame& f, int group, Message& out) {
  std::uint64_t v[kMaxCanSignals];
  unpack(spec(f.id), f, v);
  const int channels = static_cast<int>(v[1]);
  const bool continues = group == 0 || (valve_next_ == group && f.data[0] == valve_seq_ && valve_.channels == channels);
  if (!validChannels(channels) || group >= groupsOf(channels) || !continues) {
    valve_next_ = 0;
    return reject();
  }
  if (group == 0) {
    valve_ = ValveCommand{};
    valve_.channels = static_cast<std::uint8_t>(channels);
    valve_seq_ = f.data[0];
  }
  if (!fromGroup(v + 2, group, channels, valve_.valve)) {
    valve_next_ = 0;
    return reject();
  }
  valve_next_ = group + 1;
  if (valve_next_ < groupsOf(channels)) return Result::Incomplete;
  valve_next_ = 0;
  out.seq = unwrap(f.data[0]);
  out.payload = valve_;
  return Result::Message;
}

CanAssembler::Result CanAssembler::single(const CanMessageSpec& sp, const CanFrame& f, Message& out) {
  std::uint64_t v[kMaxCanSignals];
  unpack(sp, f, v);
  auto u16 = [&](int i) { return static_cast<std::uint16_t>(v[i]); };
  auto u8 = [&](int i) { return static_cast<std::uint8_t>(v[i]); };
  switch (sp.id) {
    case kCanHello: out.payload = Hello{u16(1), u16(2)}; break;
    case kCanHelloAck: {
      HelloAck h;
      h.version = u16(1);
      h.n_flex = u8(2);
      h.n_pressure = u8(3);
      h.n_valves = u8(4);
      h.sample_rate_hz = u16(5);
      // (another version's counts mean what that version says: the transport reports it)
      if (h.version == kProtocolVersion && (!validChannels(h.n_flex) || !validChannels(h.n_pressure) ||
                                            !validChannels(h.n_valves)))
        return reject();
      out.payload = h;
      break;
    }
    case kCanVent: out.payload = Vent{}; break;
    case kCanHeartbeat:
      if (v[2] > static_cast<std::uint8_t>(BoardState::Fault)) return reject();
      out.payload = Heartbeat{static_cast<std::uint32_t>(v[1]), static_cast<BoardState>(v[2]), u8(3)};
      break;
    case kCanError: out.payload = ErrorReport{u16(1), u16(2)}; break;
    default: return reject();
  }
  out.seq = unwrap(f.data[0]);
  return Result::Message;
}

CanAssembler::Result CanAssembler::feed(const CanFrame& f, Message& out) {
  const CanMessageSpec* sp = canMessage(f.id);
  if (sp == nullptr) return Result::Incomplete;  // other nodes on the bus: not ours, not an error
  if (f.dlc != sp->dlc) return reject();
  Result r;
  if (f.id >= kCanSensorFlex && f.id < kCanSensorFlex + kCanGroups) {
    r = sensorPart(f, true, static_cast<int>(f.id - kCanSensorFlex));
  } else if (f.id >= kCanSensorPressure && f.id < kCanSensorPressure + kCanGroups) {
    r = sensorPart(f, false, static_cast<int>(f.id - kCanSensorPressure));
  } else if (f.id == kCanSensorTime) {
    r = sensorTime(f, out);
  } else if (f.id >= kCanValveCommand && f.id < kCanValveCommand + kCanGroups) {
    r = valvePart(f, static_cast<int>(f.id - kCanValveCommand), out);
  } else {
    r = single(*sp, f, out);
  }
  if (r == Result::Message) ++accepted_;
  return r;
}

}  // namespace softgrip::io
