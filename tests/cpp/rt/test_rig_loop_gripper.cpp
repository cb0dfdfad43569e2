// The real RigLoop running a two-finger gripper controller (four segments on one board)
// against scripted boards on the stepped clock: one supervisor for all four channels, so a
// fault on finger 2 vents the board (both fingers) exactly as one on finger 1 does; the clamp
// on every channel; the channel mapping through the calibration; the gripper log's columns.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "record_csv.hpp"
#include "scripted_board.hpp"

using namespace softgrip;
using namespace softgrip::testing;

namespace {

// Flex counts of the four channels: (c - 2048) * 0.001 rad = 0.40, 0.45, 0.55, 0.60 rad, all
// different, so a reading taken from the wrong channel shows.
constexpr std::uint16_t kFlex[4] = {2448, 2498, 2598, 2648};
constexpr double kQ[4] = {0.40, 0.45, 0.55, 0.60};

/// A gripper controller of the test only: commands fixed pressures per segment (the last one
/// above every p_max, to be clamped) and records what it saw.
class FixedGripperController : public GripperControllerT {
 public:
  explicit FixedGripperController(const Vec<4>& u) : u_(u) { signals_ = SignalSet({"steps", "q_seen_3"}); }
  void reset(const MeasurementT<4>&) override { ++resets; }
  const Vec<4>& step(double dt, const MeasurementT<4>& m, const GripperReference& r) override {
    ++steps;
    last_q = m.q;
    last_p = m.p;
    dts.push_back(dt);
    times.push_back(m.t);
    xL.push_back(r.xL.x());
    signals_[0] = double(steps);
    signals_[1] = m.q[2];
    return u_;
  }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "fixed-gripper"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 4; }
  Vec<4> u_, last_q = Vec<4>::Zero(), last_p = Vec<4>::Zero();
  int resets = 0;
  long steps = 0;
  std::vector<double> dts, times, xL;

 private:
  SignalSet signals_;
};

// A gripper reference whose every value is a different affine function of t, so the log
// columns can be recomputed from the row's board time.
void rampReference(double t, GripperReference& r) {
  r.xL = Vec2(0.010 + 0.5 * t, 0.081 - 0.25 * t);
  r.dxL = Vec2(0.5, -0.25);
  r.ddxL = Vec2(0.0, 0.0);
  r.xE = Vec2(0.020 + 0.125 * t, -0.001);
  r.dxE = Vec2(0.125, 0.0);
  r.ddxE = Vec2(0.0, 0.0);
}

// The test segment on channel ch with a valve offset: 0 bar is 7 counts, so a vent that left
// a channel at the protocol's default of 0 counts shows.
io::SegmentCalibration seg(int ch) {
  io::SegmentCalibration s = testSegment(ch);
  s.valve.counts_at_zero = 7;
  return s;
}

rt::RigLoopConfig gripperConfig() {
  rt::RigLoopConfig c = testLoopConfig();
  for (int i = 0; i < 4; ++i) c.segment[i] = seg(i);
  return c;
}

/// The script's frames with all four channels filled (BoardScript fills channels 0-1), and
/// `edit(k, frame)` applied to frame k's sensor frame.
std::vector<rt::ScriptedMessage> gripperScript(const BoardScript& b,
                                               const std::function<void(int, io::SensorFrame&)>& edit = {}) {
  std::vector<rt::ScriptedMessage> s = b.build();
  int k = 0;
  for (rt::ScriptedMessage& m : s)
    if (auto* f = std::get_if<io::SensorFrame>(&m.message.payload)) {
      for (int c = 0; c < 4; ++c) f->flex[c] = kFlex[c], f->pressure[c] = 400;
      if (edit) edit(k, *f);
      ++k;
    }
  return s;
}

struct GripperRun {
  rt::RunSummary summary;
  std::vector<rt::SentMessage> sent;
  std::exception_ptr error;
};

GripperRun runGripper(std::vector<rt::ScriptedMessage> script, GripperControllerT& ctrl, double seconds,
                      const rt::RigLoopConfig& cfg = gripperConfig(), const std::string& log_path = "") {
  rt::SteppedClock clock(script.front().at_ns - kMs);
  rt::ReplayTransport link(clock, std::move(script));
  rt::LogWriter log(log_path, ctrl.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(link, cfg, log, &clock);
  std::atomic<bool> stop{false};
  GripperRun out;
  try {
    loop.run(ctrl, rampReference, seconds, stop);
  } catch (...) {
    out.error = std::current_exception();
  }
  out.summary = loop.summary();
  out.sent = link.sent();
  return out;
}

template <class E>
bool threw(const GripperRun& r) {
  if (!r.error) return false;
  try {
    std::rethrow_exception(r.error);
  } catch (const E&) {
    return true;
  } catch (...) {
    return false;
  }
}

struct Sent {
  std::vector<io::ValveCommand> before_vent, after_vent;
  int vents = 0;
};
Sent split(const GripperRun& r) {
  Sent s;
  for (const rt::SentMessage& m : r.sent) {
    if (std::holds_alternative<io::Vent>(m.message.payload)) ++s.vents;
    if (const auto* v = std::get_if<io::ValveCommand>(&m.message.payload))
      (s.vents == 0 ? s.before_vent : s.after_vent).push_back(*v);
  }
  return s;
}

const Vec<4> kDemand(0.3, 0.6, 0.9, 3.0);  // segment 4 (finger 2 segment 2) above p_max = 1.5

// A fault on finger 2 ends the run as one on finger 1 would: SensorFault, Vent x 3, a zero
// command on every one of the four valve channels, and nothing commanded after.
void expectBothFingersVented(const GripperRun& r) {
  EXPECT_TRUE(threw<io::SensorFault>(r));
  EXPECT_EQ(r.summary.fault, rt::Fault::Sensor);
  EXPECT_TRUE(r.summary.vent_sent);
  const Sent s = split(r);
  EXPECT_EQ(s.vents, 3);
  ASSERT_EQ(s.after_vent.size(), 3u);
  for (const io::ValveCommand& v : s.after_vent)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(v.valve[c], 7) << "valve channel " << c << " not set to 0 bar by the vent";
  // before the fault every channel was being commanded (finger 2 too)
  ASSERT_FALSE(s.before_vent.empty());
  for (int c = 0; c < 4; ++c) EXPECT_GT(s.before_vent.back().valve[c], 7) << "channel " << c;
}

}  // namespace

TEST(RigLoopGripper, FourChannelsCalibratedCommandedAndClampedUnderOneSupervisor) {
  BoardScript b(300);
  FixedGripperController c(kDemand);
  const GripperRun r = runGripper(gripperScript(b), c, 0.25);
  ASSERT_FALSE(r.error) << r.summary.fault_message;
  EXPECT_EQ(c.resets, 1);
  EXPECT_EQ(c.steps, static_cast<long>(r.summary.frames_ok));
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(c.last_q[i], kQ[i], 1e-12) << "segment " << i + 1;
    EXPECT_NEAR(c.last_p[i], 0.0, 1e-12);
  }
  const double count = 1.0 / seg(0).valve.counts_per_bar;
  const Sent s = split(r);
  ASSERT_GT(s.before_vent.size(), 200u);
  // each channel ramps at the slope limit (20 bar/s, 1 ms host periods) to its demand,
  // the over-range one to p_max: its command never exceeds 1.5 bar
  double prev[4] = {0, 0, 0, 0};
  for (const io::ValveCommand& v : s.before_vent)
    for (int ch = 0; ch < 4; ++ch) {
      const double bar = seg(ch).valve.toBar(v.valve[ch]);
      ASSERT_LE(bar, 1.5 + 0.5 * count + 1e-12) << "channel " << ch;  // (the DAC rounds to a count)
      ASSERT_LE(std::abs(bar - prev[ch]), 20.0 * 1e-3 + count + 1e-12) << "channel " << ch;
      prev[ch] = bar;
    }
  const io::ValveCommand& last = s.before_vent.back();
  const double expect[4] = {0.3, 0.6, 0.9, 1.5};
  for (int ch = 0; ch < 4; ++ch) EXPECT_EQ(last.valve[ch], seg(ch).valve.toCounts(expect[ch])) << ch;
  EXPECT_GT(r.summary.commands_clamped, 0);  // channel 3's every command was clamped
  // the controller ran on the board's time with the gripper reference at that time
  for (std::size_t k = 0; k < c.times.size(); ++k) {
    EXPECT_NEAR(c.times[k], 0.001 * k, 1e-12);
    EXPECT_NEAR(c.xL[k], 0.010 + 0.5 * c.times[k], 1e-15);
  }
}

TEST(RigLoopGripper, NaNOnFinger2FlexVentsBothFingersWithSensorFault) {
  for (int ch : {2, 3}) {
    SCOPED_TRACE("NaN on flex channel " + std::to_string(ch));
    BoardScript b(300);
    FixedGripperController c(kDemand);
    // what the board sends for a NaN reading: the invalid flag and full-scale counts
    const GripperRun r = runGripper(gripperScript(b,
                                                  [ch](int k, io::SensorFrame& f) {
                                                    if (k < 100) return;
                                                    f.status |= io::kReadingInvalid;
                                                    f.flex[ch] = 65535;
                                                  }),
                                    c, 0.25);
    expectBothFingersVented(r);
    EXPECT_EQ(c.steps, 100);  // frames 0..99 stepped, the first invalid one not
    const std::string want = "finger 2 segment " + std::to_string(ch - 1) + " flex reading";
    EXPECT_NE(r.summary.fault_message.find("board flagged a reading invalid"), std::string::npos)
        << r.summary.fault_message;
    EXPECT_NE(r.summary.fault_message.find(want), std::string::npos) << r.summary.fault_message;
    EXPECT_NE(r.summary.fault_message.find("(board channel " + std::to_string(ch) + ")"), std::string::npos);
  }
}

TEST(RigLoopGripper, ABrokenWireOnAnyChannelVentsTheBoardAndNamesItsFinger) {
  for (int ch = 0; ch < 4; ++ch) {
    SCOPED_TRACE("flex channel " + std::to_string(ch) + " reads 0 counts");
    BoardScript b(300);
    FixedGripperController c(kDemand);
    const GripperRun r = runGripper(gripperScript(b,
                                                  [ch](int k, io::SensorFrame& f) {
                                                    if (k >= 150) f.flex[ch] = 0;  // -2.048 rad: below min -1
                                                  }),
                                    c, 0.25);
    expectBothFingersVented(r);
    EXPECT_EQ(c.steps, 150);
    char want[96];
    std::snprintf(want, sizeof(want), "finger %d segment %d flex reading -2.048 rad outside [-1, 2] (board channel %d)",
                  ch / 2 + 1, ch % 2 + 1, ch);
    EXPECT_NE(r.summary.fault_message.find(want), std::string::npos) << r.summary.fault_message;
  }
}

TEST(RigLoopGripper, SegmentsReadAndCommandTheChannelsTheirCalibrationNames) {
  // finger 2 wired the other way round: segment 3 on channel 3, segment 4 on channel 2
  rt::RigLoopConfig cfg = gripperConfig();
  cfg.segment[2] = seg(3);
  cfg.segment[3] = seg(2);
  BoardScript b(100);
  FixedGripperController c(kDemand);
  const GripperRun r = runGripper(gripperScript(b), c, 0.09, cfg);
  ASSERT_FALSE(r.error) << r.summary.fault_message;
  EXPECT_NEAR(c.last_q[2], kQ[3], 1e-12);
  EXPECT_NEAR(c.last_q[3], kQ[2], 1e-12);
  const io::ValveCommand last = split(r).before_vent.back();
  // after 90 periods at 20 bar/s: segment 3 (0.9 bar demand) reached 0.9 on channel 3,
  // segment 4 (clamped to 1.5) is still ramping on channel 2, at 91 ms * 20 bar/s = 1.82 -> 1.5
  EXPECT_EQ(last.valve[3], seg(3).valve.toCounts(0.9));
  EXPECT_EQ(last.valve[2], seg(2).valve.toCounts(1.5));
}

TEST(RigLoopGripper, LogHasTheFourSegmentsAndTheGripperReferenceColumns) {
  const std::string path = ::testing::TempDir() + "gripper_log.csv";
  BoardScript b(100);
  FixedGripperController c(kDemand);
  const GripperRun r = runGripper(gripperScript(b), c, 0.05, gripperConfig(), path);
  ASSERT_FALSE(r.error) << r.summary.fault_message;
  const test::RecordCsv rec = test::readRecordCsv(path);
  EXPECT_EQ(rec.header(),
            "t,q_f1_s1,q_f1_s2,q_f2_s1,q_f2_s2,p_f1_s1,p_f1_s2,p_f2_s1,p_f2_s2,p_cmd_f1_s1,p_cmd_f1_s2,p_cmd_f2_s1,"
            "p_cmd_f2_s2,xL_ref,yL_ref,dxL_ref,dyL_ref,ddxL_ref,ddyL_ref,xE_ref,yE_ref,dxE_ref,dyE_ref,ddxE_ref,"
            "ddyE_ref,fault,latency_us,exec_us,frame_age_us,overrun,board_time_us,seq,ctrl_steps,ctrl_q_seen_3");
  EXPECT_EQ(rec.block.at(1), "fingers = 2");
  EXPECT_EQ(rec.block.at(3), "space = gripper");
  const char* kSeg[] = {"f1_s1", "f1_s2", "f2_s1", "f2_s2"};
  int rows = 0;
  for (std::size_t k = 0; k < rec.rows.size(); ++k, ++rows) {
    ASSERT_EQ(rec.rows[k].size(), rec.names.size()) << "row " << rows;
    const double t = rec.value(k, "board_time_us") * 1e-6;  // board time 0 at the first frame: the controller's t
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(rec.value(k, std::string("q_") + kSeg[i]), kQ[i], 1e-6);
    EXPECT_NEAR(rec.value(k, "xL_ref"), 0.010 + 0.5 * t, 1e-12);
    EXPECT_NEAR(rec.value(k, "yL_ref"), 0.081 - 0.25 * t, 1e-12);
    EXPECT_NEAR(rec.value(k, "dxL_ref"), 0.5, 1e-12);
    EXPECT_NEAR(rec.value(k, "xE_ref"), 0.020 + 0.125 * t, 1e-12);
    EXPECT_NEAR(rec.value(k, "yE_ref"), -0.001, 1e-12);
    EXPECT_EQ(rec.value(k, "ctrl_q_seen_3"), rec.value(k, "q_f2_s1"));
    EXPECT_LE(rec.value(k, "p_cmd_f2_s2"), 1.5 + 1e-9);
  }
  EXPECT_EQ(rows, static_cast<int>(r.summary.log_rows));
  EXPECT_GE(rows, 45);
}

TEST(RigLoopGripper, RefusedBeforeAnythingIsSent) {
  FixedGripperController c(kDemand);
  auto refusal = [&c](const rt::RigLoopConfig& cfg, rt::LogSpace space) {
    BoardScript b(10);
    rt::SteppedClock clock(b.start_ns - 2 * kMs);
    rt::ReplayTransport link(clock, gripperScript(b));
    rt::LogWriter log("", c.signals().names(), space);
    rt::RigLoop loop(link, cfg, log, &clock);
    std::atomic<bool> stop{false};
    std::string what;
    try {
      loop.run(c, rampReference, 0.005, stop);
    } catch (const std::invalid_argument& e) {
      what = e.what();
    }
    EXPECT_TRUE(link.sent().empty()) << what;
    return what;
  };
  EXPECT_NE(refusal(gripperConfig(), rt::LogSpace::Joint).find("LogSpace::Gripper"), std::string::npos);
  rt::RigLoopConfig shared = gripperConfig();
  shared.segment[3].valve.channel = 1;  // finger 2 segment 2 on finger 1's valve
  EXPECT_EQ(refusal(shared, rt::LogSpace::Gripper),
            "gripper: segments 2 and 4 (finger 1 segment 2, finger 2 segment 2) share valve channel 1");
  rt::RigLoopConfig bad = gripperConfig();
  bad.segment[2].flex.per_count = 0;
  EXPECT_NE(refusal(bad, rt::LogSpace::Gripper).find("segment[3].flex"), std::string::npos);
  EXPECT_EQ(c.resets, 0);
}

namespace {
/// Commands p_max and 0 in turn on every segment, finger 2 in antiphase to finger 1: the
/// steepest demand there is, on all four channels.
class SwingGripperController : public FixedGripperController {
 public:
  SwingGripperController() : FixedGripperController(Vec<4>::Zero()) {}
  const Vec<4>& step(double dt, const MeasurementT<4>& m, const GripperReference& r) override {
    FixedGripperController::step(dt, m, r);
    const double a = steps % 2 ? 5.0 : 0.0, b = steps % 2 ? 0.0 : 5.0;
    u_ << a, a, b, b;
    return u_;
  }
};
}  // namespace

TEST(RigLoopGripper, EveryChannelIsSlopeLimitedOnHostTimeThroughStallsAndLostFrames) {
  BoardScript b(600);
  for (int k = 200; k < 230; ++k) b.frames[k].at_ns = b.frames[230].at_ns;  // 30 ms of silence, then a burst
  b.frames.erase(b.frames.begin() + 400, b.frames.begin() + 420);  // 20 frames lost
  std::vector<std::int64_t> lateness(600, 0);
  for (int k = 100; k < 600; k += 37) lateness[static_cast<std::size_t>(k)] = 3 * kMs;  // host wake-ups late
  rt::SteppedClock clock(b.start_ns - 2 * kMs);
  clock.setLateness(lateness.data(), static_cast<std::int64_t>(lateness.size()));
  rt::ReplayTransport link(clock, gripperScript(b));
  SwingGripperController c;
  rt::LogWriter log("", c.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(link, gripperConfig(), log, &clock);
  std::atomic<bool> stop{false};
  loop.run(c, rampReference, 0.55, stop);
  ASSERT_EQ(loop.summary().fault, rt::Fault::None) << loop.summary().fault_message;
  ASSERT_GT(c.steps, 400);
  const double count = 1.0 / seg(0).valve.counts_per_bar, watchdog = gripperConfig().watchdog_s;
  double prev[4] = {0, 0, 0, 0};
  std::int64_t prev_t = -1;
  int moved[4] = {0, 0, 0, 0};
  for (const rt::SentMessage& m : link.sent()) {
    if (std::holds_alternative<io::Vent>(m.message.payload)) break;
    const auto* v = std::get_if<io::ValveCommand>(&m.message.payload);
    if (v == nullptr) continue;
    const double dt = prev_t < 0 ? 1e-3 : std::min((m.at_ns - prev_t) * 1e-9, watchdog);
    for (int ch = 0; ch < 4; ++ch) {
      const double bar = seg(ch).valve.toBar(v->valve[ch]);
      ASSERT_LE(bar, 1.5 + 0.5 * count + 1e-12) << "channel " << ch;
      ASSERT_LE(std::abs(bar - prev[ch]), 20.0 * dt + count + 1e-12)
          << "channel " << ch << " stepped " << prev[ch] << " -> " << bar << " bar in " << dt * 1e3 << " ms";
      moved[ch] += bar != prev[ch];
      prev[ch] = bar;
    }
    prev_t = m.at_ns;
  }
  for (int ch = 0; ch < 4; ++ch) EXPECT_GT(moved[ch], 100) << "channel " << ch;  // the limiter was exercised
}

TEST(RigLoopGripper, TakesOverAGraspInHandFromTheMeasuredPressures) {
  // The board reports the chambers at 0.8, 1.0, 1.2 and 1.55 bar (above p_max = 1.5) when the
  // run starts; the controller asks 0 bar everywhere. The commands leave the measured
  // pressures (clamped to p_max) at the slope limit - 20 bar/s, 0.02 bar per 1 ms period -
  // instead of starting from 0 bar, which would drop a held object.
  const double p0[4] = {0.8, 1.0, 1.2, 1.55};
  BoardScript b(100);
  FixedGripperController c(Vec<4>::Zero());
  const GripperRun r = runGripper(gripperScript(b,
                                                [&p0](int, io::SensorFrame& f) {
                                                  for (int ch = 0; ch < 4; ++ch)
                                                    f.pressure[ch] = seg(ch).pressure.toCounts(p0[ch]);
                                                }),
                                  c, 0.05);
  ASSERT_FALSE(r.error) << r.summary.fault_message;
  const Sent s = split(r);
  ASSERT_GE(s.before_vent.size(), 40u);
  for (int k = 0; k < 40; ++k)
    for (int ch = 0; ch < 4; ++ch) {
      const double from = std::min(p0[ch], 1.5);
      // (within one DAC count: from - 0.02 k can land on a half count, rounded either way)
      EXPECT_NEAR(s.before_vent[k].valve[ch], seg(ch).valve.toCounts(std::max(0.0, from - 0.02 * (k + 1))), 1)
          << "command " << k << " channel " << ch;
    }
}
