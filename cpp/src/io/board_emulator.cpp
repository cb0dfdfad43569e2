#include "softgrip/io/board_emulator.hpp"

#include "softgrip/io/monotonic_clock.hpp"

#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "softgrip/io/errors.hpp"
#include "softgrip/io/frame_codec.hpp"

namespace softgrip::io {

namespace {
void event(std::FILE* f, const char* name, std::int64_t t) {
  if (f == nullptr) return;
  std::fprintf(f, "event %s t_mono_ns=%lld\n", name, static_cast<long long>(t));
  std::fflush(f);
}
}  // namespace

BoardEmulator::BoardEmulator(SerialTransport& link, BoardPlant& plant, const BoardConfig& cfg)
    : link_(link), plant_(plant), cfg_(cfg), rng_(cfg.faults.seed) {
  const int n = plant.segments();
  const int c = cfg.channels;
  if (c < 1 || c > kMaxChannels)
    throw std::invalid_argument("board emulator: " + std::to_string(c) + " channels (a board serves 1.." +
                                std::to_string(kMaxChannels) + ")");
  if (n < 1 || n > c)
    throw std::invalid_argument("board emulator: a plant of " + std::to_string(n) + " segments (the board has " +
                                std::to_string(c) + " channels)");
  for (int i = 0; i < n; ++i) {
    const SegmentCalibration& s = cfg.segment[i];
    const int highest = std::max({s.flex.channel, s.pressure.channel, s.valve.channel});
    if (highest >= c)
      throw std::invalid_argument("board emulator: segment " + std::to_string(i + 1) + " on channel " +
                                  std::to_string(highest) + ", the board has " + std::to_string(c) +
                                  " channels (0.." + std::to_string(c - 1) + ")");
  }
  if (cfg.faults.nan_channel >= 0) {
    bool found = false;
    for (int i = 0; i < n; ++i) found |= cfg.segment[i].flex.channel == cfg.faults.nan_channel;
    if (!found)
      throw std::invalid_argument("board emulator: NaN injection on flex channel " +
                                  std::to_string(cfg.faults.nan_channel) + ", which no segment reads");
  }
}

void BoardEmulator::handle(const Message& m, std::int64_t now, std::FILE* events) {
  if (std::holds_alternative<Hello>(m.payload)) {
    HelloAck ack;
    ack.version = static_cast<std::uint16_t>(cfg_.faults.version);
    ack.n_flex = ack.n_pressure = ack.n_valves = static_cast<std::uint8_t>(cfg_.channels);
    ack.sample_rate_hz = static_cast<std::uint16_t>(cfg_.rate_hz);
    ack.setTarget("softgrip-virtual-rig");
    // A v1 or v2 board's HelloAck is the first 8 bytes of v3's (no target), under its version byte.
    std::uint8_t pkt[kMaxPacket], frame[kMaxFrame];
    const std::size_t full = encodePayload(ack, pkt + kHeaderSize);
    const std::size_t len = cfg_.faults.version < 3 ? 8 : full;
    const std::size_t n = sg_seal_frame(pkt, static_cast<std::uint8_t>(cfg_.faults.version), SG_HELLO_ACK, seq_++, len, frame);
    link_.sendRaw(frame, n);
    if (cfg_.faults.version == kProtocolVersion) {  // a (new) host: start or restart
      if (!streaming_) {
        ev_.streaming_started_ns = now;
        event(events, "streaming_started", now);
      }
      streaming_ = true;
      vented_ = false;
      last_command_ns_ = now;
    }
  } else if (const auto* c = std::get_if<ValveCommand>(&m.payload)) {
    ++ev_.commands;
    if (ev_.first_command_ns == 0) {
      ev_.first_command_ns = now;
      event(events, "first_command", now);
    }
    last_command_ns_ = now;
    if (!vented_) {
      for (int i = 0; i < plant_.segments(); ++i) p_cmd_[i] = cfg_.segment[i].valve.toBar(c->valve[cfg_.segment[i].valve.channel]);
      plant_.setCommand(p_cmd_);
    }
  } else if (std::holds_alternative<Vent>(m.payload)) {
    if (ev_.vent_received_ns == 0) {
      ev_.vent_received_ns = now;
      event(events, "vent_received", now);
      if (events != nullptr)
        std::fprintf(events, "stats_at_vent frames_sent=%llu corrupted=%llu dropped=%llu commands=%llu unsent=%llu\n",
                     static_cast<unsigned long long>(ev_.frames_sent),
                     static_cast<unsigned long long>(ev_.frames_corrupted),
                     static_cast<unsigned long long>(ev_.frames_dropped),
                     static_cast<unsigned long long>(ev_.commands),
                     static_cast<unsigned long long>(ev_.frames_unsent));
    }
    vented_ = true;
    plant_.vent();
  }
}

void BoardEmulator::sendBytes(const std::uint8_t* frame, std::size_t n) {
  if (!link_.sendRaw(frame, n)) ++ev_.frames_unsent;
  ++ev_.frames_sent;
}

void BoardEmulator::remember(const std::uint8_t* frame, std::size_t n) {
  const std::size_t k = history_n_++ % kHistory;
  std::memcpy(history_[k], frame, n);
  history_len_[k] = n;
}

namespace {
bool due(double at_s, double ts) { return at_s >= 0 && ts >= at_s; }
}  // namespace

void BoardEmulator::sendFrame(const SensorFrame& f, double ts, std::FILE* events) {
  const FaultInjection& fi = cfg_.faults;
  const std::int64_t now = monotonicNs();
  if (due(fi.freeze_at_s, ts) && history_n_ > 0) {  // the same bytes again and again
    if (!frozen_) event(events, "frozen", now);
    frozen_ = true;
    const std::size_t k = (history_n_ - 1) % kHistory;
    sendBytes(history_[k], history_len_[k]);
    return;
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (fi.drop_fraction > 0 && u(rng_) < fi.drop_fraction) {
    ++ev_.frames_dropped;
    ++seq_;  // the frame existed: the host sees a gap in the sequence
    return;
  }
  std::uint8_t frame[kMaxFrame];
  const std::size_t n = encodeFrame(Message{seq_++, f}, frame, static_cast<std::uint8_t>(fi.version));
  remember(frame, n);
  if (fi.corrupt_fraction > 0 && u(rng_) < fi.corrupt_fraction) {
    // change one byte of the body to another non-zero value (a line error, not a framing gap)
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, n - 2)(rng_);
    frame[i] = static_cast<std::uint8_t>(frame[i] == 0xFF ? 0x01 : frame[i] + 1);
    ++ev_.frames_corrupted;
  }
  if (due(fi.reorder_at_s, ts) && !reordered_) {  // hold this one back, send it after the next
    reordered_ = true;
    std::memcpy(held_, frame, n);
    held_len_ = n;
    event(events, "reordered", now);
    return;
  }
  sendBytes(frame, n);
  if (held_len_ > 0) {
    sendBytes(held_, held_len_);
    held_len_ = 0;
  }
  if (due(fi.duplicate_at_s, ts) && !duplicated_) {
    duplicated_ = true;
    event(events, "duplicated", now);
    for (int k = 0; k < fi.duplicate_count; ++k) sendBytes(frame, n);
  }
  if (due(fi.replay_at_s, ts) && !replayed_ && history_n_ > 50) {
    replayed_ = true;
    event(events, "replayed", now);
    for (int k = 0; k < fi.replay_count; ++k) {
      const std::size_t j = (history_n_ - 51 + static_cast<std::size_t>(k)) % kHistory;
      sendBytes(history_[j], history_len_[j]);
    }
  }
}

void BoardEmulator::sendExtras(double ts, std::FILE* events) {
  const FaultInjection& fi = cfg_.faults;
  const std::int64_t now = monotonicNs();
  std::uint8_t frame[kMaxFrame];
  if (fi.heartbeat_every_ms > 0 && ts >= next_heartbeat_s_) {
    next_heartbeat_s_ = ts + fi.heartbeat_every_ms * 1e-3;
    Heartbeat hb{static_cast<std::uint32_t>(ts * 1e6), BoardState::Streaming, 0};
    link_.sendRaw(frame, encodeFrame(Message{seq_++, hb}, frame, static_cast<std::uint8_t>(fi.version)));
  }
  if (due(fi.error_at_s, ts) && !error_sent_) {
    error_sent_ = true;
    event(events, "error_sent", now);
    link_.sendRaw(frame, encodeFrame(Message{seq_++, ErrorReport{0x0101, 1}}, frame,
                                     static_cast<std::uint8_t>(fi.version)));
  }
  if (due(fi.foreign_at_s, ts) && !foreign_sent_) {
    foreign_sent_ = true;
    event(events, "foreign_version_sent", now);
    link_.sendRaw(frame, encodeFrame(Message{seq_++, SensorFrame{}}, frame, kProtocolVersion + 1));
  }
  if (due(fi.self_vent_at_s, ts) && !self_vented_) {
    self_vented_ = vented_ = true;
    plant_.vent();
    event(events, "self_vent", now);
  }
}

void BoardEmulator::run(const std::atomic<bool>& stop, double max_s, std::FILE* events) {
  try {
    loop(stop, max_s, events);
  } catch (const TransportError& e) {
    // The host closed the link: a board vents when its host disappears.
    vented_ = true;
    plant_.vent();
    event(events, "link_closed_vent", monotonicNs());
  }
  if (events != nullptr)
    std::fprintf(events, "stats frames_sent=%llu corrupted=%llu dropped=%llu commands=%llu unsent=%llu\n",
                 static_cast<unsigned long long>(ev_.frames_sent), static_cast<unsigned long long>(ev_.frames_corrupted),
                 static_cast<unsigned long long>(ev_.frames_dropped), static_cast<unsigned long long>(ev_.commands),
                 static_cast<unsigned long long>(ev_.frames_unsent));
}

void BoardEmulator::loop(const std::atomic<bool>& stop, double max_s, std::FILE* events) {
  const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / cfg_.rate_hz));
  const double dt = period * 1e-9;
  const std::int64_t t0 = monotonicNs();
  std::int64_t deadline = t0;
  Message m;
  stopped_streaming_ = paused_ = faulted_ = false;
  std::int64_t ticks = 0;
  while (!stop.load(std::memory_order_relaxed)) {
    if (!streaming_) {  // idle: wait for a Hello
      if (link_.receive(m, std::chrono::milliseconds(10)) == RecvStatus::Message) handle(m, monotonicNs(), events);
      deadline = monotonicNs();
      if (max_s > 0 && (monotonicNs() - t0) * 1e-9 > max_s) break;
      continue;
    }
    sleepUntilNs(deadline);
    deadline += period;
    const std::int64_t now = monotonicNs();
    if (max_s > 0 && (now - t0) * 1e-9 > max_s) break;
    while (link_.receive(m, std::chrono::nanoseconds(0)) == RecvStatus::Message) handle(m, now, events);
    checkCommandTimeout(now, events);
    plant_.advance(dt);
    ++ticks;
    const double ts = (now - ev_.streaming_started_ns) * 1e-9;
    if (silent(ts, now, events)) continue;
    SensorFrame f = sample(ticks, period, ts, now, events);
    sendExtras(ts, events);
    if (vented_) f.status |= kValvesVented;
    sendFrame(f, ts, events);
  }
}

void BoardEmulator::checkCommandTimeout(std::int64_t now, std::FILE* events) {
  // The host stopped commanding -> vent on our own.
  if (vented_ || now - last_command_ns_ <= static_cast<std::int64_t>(cfg_.command_timeout_s * 1e9)) return;
  vented_ = true;
  plant_.vent();
  ev_.command_timeout_ns = now;
  event(events, "last_command", last_command_ns_);  // the tick that read it
  event(events, "command_timeout_vent", now);
}

bool BoardEmulator::silent(double ts, std::int64_t now, std::FILE* events) {
  const FaultInjection& fi = cfg_.faults;
  if (fi.stop_after_s >= 0 && ts >= fi.stop_after_s) {
    if (!stopped_streaming_) {
      stopped_streaming_ = true;
      ev_.streaming_stopped_ns = now;
      event(events, "streaming_stopped", now);
    }
    return true;
  }
  if (fi.pause_at_s >= 0 && ts >= fi.pause_at_s && ts < fi.pause_at_s + fi.pause_ms * 1e-3) {
    if (!paused_) {
      paused_ = true;
      event(events, "pause_started", now);
    }
    return true;
  }
  return false;
}

SensorFrame BoardEmulator::sample(std::int64_t ticks, std::int64_t period, double ts, std::int64_t now,
                                  std::FILE* events) {
  const FaultInjection& fi = cfg_.faults;
  double q[kMaxChannels], p[kMaxChannels];
  plant_.read(q, p);
  SensorFrame f;
  f.channels = static_cast<std::uint8_t>(cfg_.channels);
  // Stamp with the simulated sampling instant (the plant advances exactly one period per
  // tick), not the wake-up time: a real board stamps its ADC's sampling clock.
  f.board_time_us = static_cast<std::uint32_t>(ticks * (period / 1000));
  if (due(fi.clock_step_at_s, ts)) {
    if (!clock_stepped_) event(events, "clock_stepped", now);
    clock_stepped_ = true;
    f.board_time_us += static_cast<std::uint32_t>(static_cast<std::int64_t>(std::llround(fi.clock_step_ms * 1e3)));
  }
  if (due(fi.reserved_status_at_s, ts)) f.status |= 1u << 3;
  if (due(fi.adc_overrun_at_s, ts) && adc_overruns_left_ != 0) {
    if (adc_overruns_left_ < 0) adc_overruns_left_ = fi.adc_overrun_frames;
    --adc_overruns_left_;
    f.status |= kAdcOverrun;
  }
  const bool nan_now = fi.nan_at_s >= 0 && ts >= fi.nan_at_s;
  const bool oor_now = fi.out_of_range_at_s >= 0 && ts >= fi.out_of_range_at_s;
  if ((nan_now || oor_now) && !faulted_) {
    faulted_ = true;
    ev_.fault_injected_ns = now;
    event(events, nan_now ? "nan_injected" : "out_of_range_injected", now);
  }
  for (int i = 0; i < plant_.segments(); ++i) {
    const SegmentCalibration& s = cfg_.segment[i];
    if (nan_now && (fi.nan_channel < 0 ? i == 0 : s.flex.channel == fi.nan_channel)) q[i] = NAN;
    if (!std::isfinite(q[i]) || !std::isfinite(p[i])) f.status |= kReadingInvalid;
    f.flex[s.flex.channel] = oor_now ? 65535 : (std::isfinite(q[i]) ? s.flex.toCounts(q[i]) : 65535);
    f.pressure[s.pressure.channel] = std::isfinite(p[i]) ? s.pressure.toCounts(p[i]) : 65535;
  }
  return f;
}

}  // namespace softgrip::io
