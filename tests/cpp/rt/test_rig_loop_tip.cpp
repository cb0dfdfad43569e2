// The RigLoop with a fingertip controller and a scripted tip source on the SteppedClock: the
// tip's time on the measurement clock, the tip watchdog's vent (exactly when the newest valid
// tip passes tip_max_age_s) and its hold, invalid tips not feeding it, and the refusal to
// start a fingertip controller without a tip source. Expected times are worked out from the
// script (camera frames every 16.667 ms, 25 ms late; board frame k sent at start + k + 0.3 ms
// and so read at the wake-up at start + (k + 1) ms) and from the host times of the valve
// commands the loop sent (one per period, at its wake-up), not from the loop's own records.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scripted_board.hpp"

using namespace softgrip;
using namespace softgrip::testing;

namespace {

/// Tips that arrive at given host times (the clock the loop runs on).
class ScriptedTips final : public io::TipSource {
 public:
  struct Arrival {
    std::int64_t at_ns;
    io::TipSample sample;
  };
  ScriptedTips(rt::SteppedClock& clock, std::vector<Arrival> a) : clock_(clock), arrivals_(std::move(a)) {}
  bool poll(std::int64_t) override {  // a script of arrivals: the receiver's refusals are test_tip_receiver's
    bool fresh = false;
    while (next_ < arrivals_.size() && arrivals_[next_].at_ns <= clock_.nowNs()) {
      newest_ = arrivals_[next_++].sample;
      have_ = fresh = true;
      ++counts_.received, ++counts_.accepted;
      if (newest_.valid()) valid_ = newest_, have_valid_ = true;
    }
    return fresh;
  }
  int fingers() const override { return 1; }
  bool hasSample(int) const override { return have_; }
  const io::TipSample& newest(int) const override { return newest_; }
  bool hasValid(int) const override { return have_valid_; }
  const io::TipSample& newestValid(int) const override { return valid_; }
  io::TipReceiverCounts counts() const override { return counts_; }

 private:
  rt::SteppedClock& clock_;
  std::vector<Arrival> arrivals_;
  std::size_t next_ = 0;
  io::TipSample newest_{}, valid_{};
  bool have_ = false, have_valid_ = false;
  io::TipReceiverCounts counts_;
};

/// Records the time, tip and reference it is given each step; commands a constant 0.3 bar.
class TipRecorder final : public TipControllerT<2> {
 public:
  void reset(const MeasurementT<2>&) override { ++resets; }
  const Vec<2>& step(double, const MeasurementT<2>& m, const TipReference& r) override {
    times.push_back(m.t);
    tips.push_back(m.tips[0]);
    refs.push_back(r.x);
    u_.setConstant(0.3);
    return u_;
  }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "tip_recorder"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 2; }
  unsigned reads() const override { return kSignalAngles | kSignalTip; }
  std::vector<double> times;
  std::vector<TipSample> tips;
  std::vector<Vec2> refs;
  int resets = 0;

 private:
  SignalSet signals_;
  Vec2 u_ = Vec2::Zero();
};

constexpr std::int64_t kStart = 1'000'000'000;  // BoardScript's default start
constexpr std::int64_t kFramePeriod = 16'667'000;  // 60 Hz camera
constexpr std::int64_t kLatency = 25 * kMs;

// Camera frame j: captured at kStart + j * 16.667 ms, arriving kLatency later; `lost(j)`
// marks frames sent as Lost; frames for which `silent(j)` never arrive.
template <class Lost, class Silent>
std::vector<ScriptedTips::Arrival> camera(int frames, Lost lost, Silent silent) {
  std::vector<ScriptedTips::Arrival> out;
  for (int j = 0; j < frames; ++j) {
    if (silent(j)) continue;
    io::TipSample s;
    s.seq = static_cast<std::uint32_t>(j);
    s.capture_time_us = static_cast<std::uint64_t>((kStart + j * kFramePeriod) / 1000);
    s.status = lost(j) ? io::TipStatus::Lost : io::TipStatus::Valid;
    s.x = lost(j) ? NAN : 0.06f + 0.001f * j;
    s.y = lost(j) ? NAN : 0.1f;
    out.push_back({kStart + j * kFramePeriod + kLatency, s});
  }
  return out;
}
auto never = [](int) { return false; };

using TipRun = ScriptedRun;

TipRun runTips(const BoardScript& script, TipRecorder& ctrl, std::vector<ScriptedTips::Arrival> tips, double seconds,
               rt::RigLoopConfig cfg, bool with_source = true, const std::vector<std::int64_t>& lateness_ns = {}) {
  rt::SteppedClock clock(script.start_ns - 2 * kMs);
  clock.setLateness(lateness_ns.data(), static_cast<std::int64_t>(lateness_ns.size()));
  rt::ReplayTransport link(clock, script.build());
  ScriptedTips source(clock, std::move(tips));
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Tip);
  rt::RigLoop loop(link, cfg, log, &clock);
  if (with_source) loop.setTipSource(&source);
  std::atomic<bool> stop{false};
  TipRun out;
  const rt::TipReferenceFn ref = [](double t, TipReference& r) {
    r.x = Vec2(0.06 + t, 0.1);
    r.dx = Vec2(1.0, 0.0);
    r.ddx.setZero();
  };
  try {
    loop.run(ctrl, ref, seconds, stop);
  } catch (...) {
    out.error = std::current_exception();
  }
  out.summary = loop.summary();
  out.sent = link.sent();
  return out;
}

rt::RigLoopConfig tipConfig(double max_age_s, rt::RigLoopConfig::TipStaleReaction on_stale) {
  rt::RigLoopConfig c = testLoopConfig();
  c.watchdog_s = 0.2;
  c.tip_max_age_s = max_age_s;
  c.tip_on_stale = on_stale;
  return c;
}

std::int64_t firstVentNs(const TipRun& r) {
  for (const rt::SentMessage& m : r.sent)
    if (std::holds_alternative<io::Vent>(m.message.payload)) return m.at_ns;
  return -1;
}

}  // namespace

TEST(RigLoopTip, TheTipCarriesItsCaptureTimeOnTheMeasurementClock) {
  BoardScript b(300);
  TipRecorder c;
  const TipRun r = runTips(b, c, camera(20, never, never), 0.25, tipConfig(0.1, rt::RigLoopConfig::TipStaleReaction::Vent));
  ASSERT_FALSE(r.error);
  ASSERT_GT(c.tips.size(), 200u);
  // Step k is on board frame k (m.t = k ms), in the period that sent command k at host time
  // w_k. The newest camera frame by then is j = floor((w_k - start - 25 ms) / 16.667 ms). The
  // documented mapping: tip.t = m.t - (w_k - capture_j), the tip's age on the host clock
  // carried over to the measurement clock.
  const std::vector<Command> cmds = valveCommands(r);
  ASSERT_EQ(cmds.size(), c.tips.size());
  int checked = 0;
  for (std::size_t k = 0; k < c.tips.size(); ++k) {
    EXPECT_NEAR(c.times[k], 1e-3 * k, 1e-12);
    const std::int64_t wake = cmds[k].at_ns;
    if (wake - kStart < kLatency) {
      EXPECT_FALSE(c.tips[k].valid);
      continue;
    }
    const std::int64_t j = (wake - kStart - kLatency) / kFramePeriod;
    ASSERT_TRUE(c.tips[k].valid) << k;
    EXPECT_EQ(c.tips[k].seq, static_cast<std::uint32_t>(j));
    const double capture_us = static_cast<double>((kStart + j * kFramePeriod) / 1000);  // as stamped
    EXPECT_NEAR(c.tips[k].t, 1e-3 * k - (wake / 1000 - capture_us) * 1e-6, 1e-12) << k;
    EXPECT_FLOAT_EQ(static_cast<float>(c.tips[k].x[0]), 0.06f + 0.001f * j);
    ++checked;
  }
  EXPECT_GT(checked, 200);
  EXPECT_EQ(r.summary.tip_stale_periods, 0u);
  EXPECT_TRUE(r.summary.tip_source);
  // the newest valid tip is at most latency + one camera period + one loop period old
  EXPECT_LE(r.summary.tip_age_max_ms, 25.0 + 16.667 + 1.0);
}

// A real host wakes up late by a varying amount, so "now" (the wake-up) and m.t (the board
// frame read then) are not a fixed distance apart. A frame's capture time is mapped onto the
// measurement clock once, in the period it arrives, and kept bit for bit while it is the
// newest: a time that moved every period made the fingertip controllers take one frame as
// ~13 new samples (TipEstimatorT::record).
TEST(RigLoopTip, AFramesCaptureTimeIsMappedOnceAndKeptThroughWakeJitter) {
  BoardScript b(300);
  TipRecorder c;
  std::vector<std::int64_t> late(400);
  for (std::size_t i = 0; i < late.size(); ++i) late[i] = static_cast<std::int64_t>((i * 7) % 5) * 50'000;  // 0-0.2 ms
  const TipRun r = runTips(b, c, camera(20, never, never), 0.25,
                           tipConfig(0.1, rt::RigLoopConfig::TipStaleReaction::Vent), true, late);
  ASSERT_FALSE(r.error);
  const std::vector<Command> cmds = valveCommands(r);
  ASSERT_EQ(cmds.size(), c.tips.size());
  int frames = 0, moved = 0;
  for (std::size_t k = 0; k < c.tips.size(); ++k) {
    if (!c.tips[k].valid) continue;
    EXPECT_NEAR(c.times[k], 1e-3 * k, 1e-12) << k;  // board frame k (sent 0.3 ms before the on-time wake-up)
    const std::uint32_t j = c.tips[k].seq;
    const double capture_us = static_cast<double>((kStart + std::int64_t(j) * kFramePeriod) / 1000);
    const double mapped_now = 1e-3 * k - (cmds[k].at_ns / 1000 - capture_us) * 1e-6;
    if (k == 0 || !c.tips[k - 1].valid || c.tips[k - 1].seq != j) {  // the period it arrived
      ++frames;
      EXPECT_NEAR(c.tips[k].t, mapped_now, 1e-12) << k;
      continue;
    }
    EXPECT_EQ(c.tips[k].t, c.tips[k - 1].t) << k;  // kept, bit for bit
    if (std::abs(mapped_now - c.tips[k].t) > 50e-6) ++moved;
  }
  EXPECT_GE(frames, 12);
  EXPECT_GT(moved, 100);  // mapped again each period, the time would have moved by the jitter
}

TEST(RigLoopTip, ACameraThatStopsVentsWhenTheNewestValidTipPassesMaxAge) {
  BoardScript b(300);
  TipRecorder c;
  // frames 0..5 arrive (the last captured at 83.335 ms), then nothing
  const TipRun r = runTips(b, c, camera(6, never, never), 0.25, tipConfig(0.050, rt::RigLoopConfig::TipStaleReaction::Vent));
  ASSERT_TRUE(r.error);
  EXPECT_THROW(std::rethrow_exception(r.error), rt::TipStale);
  EXPECT_EQ(r.summary.fault, rt::Fault::TipStale);
  EXPECT_TRUE(r.summary.vent_sent);
  // age = wake - 83.335 ms > 50 ms first at the wake-up at 134 ms (133.335 is not a wake-up)
  EXPECT_EQ(firstVentNs(r) - kStart, 134 * kMs);
  EXPECT_EQ(r.summary.tip_stale_periods, 1u);
  EXPECT_EQ(c.tips.size(), 133u);  // stepped at the wake-ups at 1..133 ms, not at the stale one
}

TEST(RigLoopTip, LostTipsDoNotFeedTheTipWatchdog) {
  BoardScript b(300);
  TipRecorder c;
  // the camera keeps sending, but from frame 6 on every frame is Lost (marker occluded)
  const TipRun r = runTips(b, c, camera(20, [](int j) { return j >= 6; }, never), 0.25,
                           tipConfig(0.050, rt::RigLoopConfig::TipStaleReaction::Vent));
  EXPECT_EQ(r.summary.fault, rt::Fault::TipStale);
  EXPECT_EQ(firstVentNs(r) - kStart, 134 * kMs);
  // the controller saw the Lost frames as invalid tips, never an old position as new
  // (frame 0 arrives at 25 ms: read at that wake-up, step 24; frame 6, captured at 100.002 ms,
  // arrives at 125.002 ms: read at the wake-up at 126 ms, step 125)
  ASSERT_EQ(c.tips.size(), 133u);
  for (std::size_t k = 0; k < c.tips.size(); ++k) EXPECT_EQ(c.tips[k].valid, k >= 24 && k < 125) << k;
}

TEST(RigLoopTip, HoldKeepsTheLastOutputAndResumesWhenTipsReturn) {
  BoardScript b(300);
  TipRecorder c;
  // frames 6..9 never arrive: the newest valid tip is frame 5 (83.335 ms) until frame 10
  // (166.67 ms) arrives at 191.67 ms
  const TipRun r = runTips(b, c, camera(20, never, [](int j) { return j >= 6 && j <= 9; }), 0.25,
                           tipConfig(0.050, rt::RigLoopConfig::TipStaleReaction::Hold));
  ASSERT_FALSE(r.error);
  EXPECT_EQ(r.summary.fault, rt::Fault::None);
  // stale in the periods at 134 .. 191 ms: 58 periods, in which the frames 133 .. 190 are
  // read but not stepped on
  EXPECT_EQ(r.summary.tip_stale_periods, 58u);
  const std::vector<Command> cmds = valveCommands(r);
  EXPECT_EQ(c.tips.size(), cmds.size() - 58u);
  for (double t : c.times) EXPECT_FALSE(t >= 0.1325 && t < 0.1905) << t;
  EXPECT_NEAR(c.times[133], 0.191, 1e-12);  // the first step after the hold
  // the valves kept the controller's last output (0.3 bar, through the slope limit) throughout
  for (const Command& cmd : cmds)
    if (cmd.at_ns - kStart >= 134 * kMs && cmd.at_ns - kStart < 192 * kMs)
      EXPECT_NEAR(cmd.bar[0], 0.3, 1.0 / 1365 + 1e-12);
}

TEST(RigLoopTip, AFingertipControllerWithoutATipSourceIsRefusedBeforeAnythingIsSent) {
  BoardScript b(10);
  TipRecorder c;
  const TipRun r = runTips(b, c, {}, 0.01, tipConfig(0.1, rt::RigLoopConfig::TipStaleReaction::Vent), false);
  ASSERT_TRUE(r.error);
  try {
    std::rethrow_exception(r.error);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tip"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(r.sent.empty());
  EXPECT_EQ(c.resets, 0);
}

TEST(RigLoopTip, AFingertipLogHasTheTipColumnsInPlaceOfQd) {
  const rt::LogWriter tip("", {"a"}, rt::LogSpace::Tip);
  const std::string& h = tip.header();
  EXPECT_EQ(h.substr(h.rfind('\n', h.size() - 2) + 1),
            "t,q_1,q_2,p_1,p_2,p_cmd_1,p_cmd_2,xd_x,xd_y,dxd_x,dxd_y,ddxd_x,ddxd_y,fault,tip_t,tip_x,tip_y,tip_valid,tip_seq,"
            "latency_us,exec_us,frame_age_us,overrun,board_time_us,seq,ctrl_a\n");
  // and a joint-space log for a fingertip controller is refused before anything is sent
  BoardScript b(10);
  TipRecorder c;
  rt::SteppedClock clock(b.start_ns - 2 * kMs);
  rt::ReplayTransport link(clock, b.build());
  ScriptedTips source(clock, {});
  rt::LogWriter joint("", c.signals().names());
  rt::RigLoop loop(link, tipConfig(0.1, rt::RigLoopConfig::TipStaleReaction::Vent), joint, &clock);
  loop.setTipSource(&source);
  std::atomic<bool> stop{false};
  const rt::TipReferenceFn ref = [](double, TipReference& r) { r = TipReference{}; };
  EXPECT_THROW(loop.run(c, ref, 0.01, stop), std::invalid_argument);
  EXPECT_TRUE(link.sent().empty());
}
