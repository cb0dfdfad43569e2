// A board written down as a script (rt::ReplayTransport on a SteppedClock): the real RigLoop
// runs against it faster than real time, with every host wake-up at a known time, so the
// tests can state exact bounds (watchdog + one period, the slope limit per host period).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "loop_fixture.hpp"
#include "softgrip/rt/replay_transport.hpp"

namespace softgrip::testing {

constexpr std::int64_t kMs = 1'000'000;

/// A board streaming at 1 kHz: frame k (k = 0, 1, ...) is delivered 0.3 ms after the k-th
/// host deadline (so the loop reads it in period k), with seq k + 1 (the HelloAck is seq 0)
/// and board time k ms. Tests edit the frames before building the script.
struct BoardScript {
  struct Frame {
    std::int64_t at_ns;
    std::uint16_t seq;
    std::uint32_t board_time_us;
    std::uint16_t status = 0;
    std::uint8_t version = io::kProtocolVersion;
    std::uint16_t flex = 2448;  // (2448 - 2048) * 0.001 = 0.4 rad
  };
  std::int64_t start_ns;
  io::HelloAck hello_ack{};  ///< the handshake answer (4 channels of each kind)
  std::uint8_t hello_ack_version = io::kProtocolVersion;  ///< its frame's version byte
  std::vector<Frame> frames;
  std::vector<rt::ScriptedMessage> extra;  ///< other messages (heartbeats, errors)
  std::int64_t link_full_from_ns = 0, link_full_until_ns = 0;  ///< the host's sends refused meanwhile

  BoardScript(int n, std::int64_t start_ns = 1'000'000'000) : start_ns(start_ns) {
    for (int k = 0; k < n; ++k)
      frames.push_back({start_ns + k * kMs + 300'000, static_cast<std::uint16_t>(k + 1),
                        static_cast<std::uint32_t>(k * 1000)});
  }
  std::vector<rt::ScriptedMessage> build() const {
    std::vector<rt::ScriptedMessage> s;
    s.push_back({start_ns - kMs, hello_ack_version, io::Message{0, hello_ack}});
    for (const Frame& f : frames) {
      io::SensorFrame sf;
      sf.board_time_us = f.board_time_us;
      sf.flex = {f.flex, f.flex, 0, 0};
      sf.pressure = {400, 400, 0, 0};  // 0 bar
      sf.status = f.status;
      s.push_back({f.at_ns, f.version, io::Message{f.seq, sf}});
    }
    s.insert(s.end(), extra.begin(), extra.end());
    std::stable_sort(s.begin(), s.end(), [](const rt::ScriptedMessage& a, const rt::ScriptedMessage& b) {
      return a.at_ns < b.at_ns;
    });
    return s;
  }
};

/// Commands p_max and 0 in turn (the steepest demand there is) and records each step.
class SwingController : public ConstantController {
 public:
  explicit SwingController(double high) : ConstantController(0.0), high_(high) {}
  const Vec<2>& step(double dt, const MeasurementT<2>& m, const ReferenceT<2>& r) override {
    ConstantController::step(dt, m, r);
    dts.push_back(dt);
    times.push_back(m.t);
    u_.setConstant(steps % 2 ? high_ : 0.0);
    return u_;
  }
  std::vector<double> dts, times;

 private:
  double high_;
};

struct ScriptedRun {
  rt::RunSummary summary;
  std::vector<rt::SentMessage> sent;
  std::exception_ptr error;
};

/// Runs the loop (its clock starts at the script's start) against the script for `seconds`.
inline ScriptedRun runScript(const BoardScript& script, ControllerT<2>& ctrl, double seconds,
                             rt::RigLoopConfig cfg = testLoopConfig(),
                             const std::vector<std::int64_t>& lateness_ns = {},
                             const rt::ReferenceFn& reference = zeroReference) {
  rt::SteppedClock clock(script.start_ns - 2 * kMs);
  clock.setLateness(lateness_ns.data(), static_cast<std::int64_t>(lateness_ns.size()));
  rt::ReplayTransport link(clock, script.build());
  link.refuseSends(script.link_full_from_ns, script.link_full_until_ns);
  rt::LogWriter log("", ctrl.signals().names());
  rt::RigLoop loop(link, cfg, log, &clock);
  std::atomic<bool> stop{false};
  ScriptedRun out;
  try {
    loop.run(ctrl, reference, seconds, stop);
  } catch (...) {
    out.error = std::current_exception();
  }
  out.summary = loop.summary();
  out.sent = link.sent();
  return out;
}

/// Every valve command the host sent, in bar per channel, with its host time.
struct Command {
  std::int64_t at_ns;
  double bar[2];
};
inline std::vector<Command> valveCommands(const ScriptedRun& run, bool stop_at_vent = true) {
  std::vector<Command> out;
  const io::SegmentCalibration s0 = testSegment(0), s1 = testSegment(1);
  for (const rt::SentMessage& m : run.sent) {
    if (stop_at_vent && std::holds_alternative<io::Vent>(m.message.payload)) break;
    if (const auto* v = std::get_if<io::ValveCommand>(&m.message.payload))
      out.push_back({m.at_ns, {s0.valve.toBar(v->valve[0]), s1.valve.toBar(v->valve[1])}});
  }
  return out;
}

/// The slope limit against host time: between consecutive commands at most r * (time between
/// them) per channel, and never more than r * the watchdog (one DAC count of slack).
inline void expectSlopeLimitedOnHostTime(const std::vector<Command>& cmds, double r_bar_per_s, double watchdog_s) {
  const double count = 1.0 / testSegment(0).valve.counts_per_bar;
  double prev[2] = {0, 0};
  std::int64_t prev_t = cmds.empty() ? 0 : cmds.front().at_ns - kMs;
  for (const Command& c : cmds) {
    const double dt = std::min((c.at_ns - prev_t) * 1e-9, watchdog_s);
    for (int i = 0; i < 2; ++i)
      ASSERT_LE(std::abs(c.bar[i] - prev[i]), r_bar_per_s * dt + count + 1e-12)
          << "channel " << i << " stepped " << prev[i] << " -> " << c.bar[i] << " bar in " << dt * 1e3 << " ms";
    prev[0] = c.bar[0], prev[1] = c.bar[1];
    prev_t = c.at_ns;
  }
}

}  // namespace softgrip::testing
