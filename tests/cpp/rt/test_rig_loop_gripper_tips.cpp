// The gripper run with a tip stream: the real RigLoop on a scripted four-channel board (stepped
// clock) and a real io::TipReceiver on a UDP socket, fed by a "camera" that sends each finger's
// tip datagram (docs/protocol.md, "Tip stream") at the host time the frame would arrive. The
// shaped-locked controller with use_camera_tips is handed each finger's tip in m.tips[f], in the
// gripper frame, with its capture time on the measurement clock; the controller's output is
// what it gives on exactly those measurements, and not what it gives without the tips. A
// finger whose tips never come makes the tip watchdog vent (TipStale) naming the finger.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scripted_board.hpp"
#include "softgrip/control/controller_factory.hpp"
#include "softgrip/io/tip_datagram.hpp"

using namespace softgrip;
using namespace softgrip::testing;

namespace {

constexpr std::int64_t kStart = 1'000'000'000;     // BoardScript's default start
constexpr std::int64_t kFramePeriod = 16'667'000;  // a 60 Hz camera
constexpr std::int64_t kLatency = 20 * kMs;        // frame captured -> datagram sent

/// Where finger f's (0-based) tip is in camera frame j [m], gripper frame: near where the
/// fingers' tips are at the board's angles, moving a little from frame to frame.
io::TipSample cameraTip(int f, std::uint32_t j) {
  io::TipSample s;
  s.finger = static_cast<std::uint8_t>(f);
  s.status = io::TipStatus::Valid;
  s.seq = j;
  s.capture_time_us = static_cast<std::uint64_t>((kStart + std::int64_t(j) * kFramePeriod) / 1000);
  s.x = f == 0 ? 0.052f - 0.0001f * float(j) : -0.047f + 0.0001f * float(j);
  s.y = 0.128f + 0.00005f * float(j);
  s.quality_um = 20;
  return s;
}

/// The loop's clock: the stepped clock, and at every wake-up the camera's datagrams that have
/// arrived by then are sent, over UDP, to the receiver's port (the tracker's side of the
/// stream; the loop drains the receiver itself).
class CameraClock final : public rt::LoopClock {
 public:
  CameraClock(rt::SteppedClock& clock, int port, std::vector<int> fingers, int frames)
      : clock_(clock), fingers_(std::move(fingers)), frames_(frames) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    to_.sin_family = AF_INET;
    to_.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &to_.sin_addr);
  }
  ~CameraClock() override { ::close(fd_); }
  std::int64_t nowNs() override { return clock_.nowNs(); }
  void sleepUntilNs(std::int64_t t_ns) override {
    clock_.sleepUntilNs(t_ns);
    for (; next_ < frames_ && kStart + std::int64_t(next_) * kFramePeriod + kLatency <= clock_.nowNs(); ++next_)
      for (int f : fingers_) {
        std::uint8_t buf[io::kTipDatagramSize];
        const std::size_t n = io::encodeTipDatagram(cameraTip(f, std::uint32_t(next_)), buf);
        ::sendto(fd_, buf, n, 0, reinterpret_cast<const sockaddr*>(&to_), sizeof(to_));
        ++sent;
      }
  }
  std::uint64_t sent = 0;

 private:
  rt::SteppedClock& clock_;
  std::vector<int> fingers_;
  int frames_, next_ = 0, fd_ = -1;
  sockaddr_in to_{};
};

/// The shaped-locked controller, and what it was handed each step.
class Seen final : public GripperControllerT {
 public:
  explicit Seen(GripperControllerT& c) : c_(c) {}
  void reset(const MeasurementT<4>& m) override { c_.reset(m), reset_at = m; }
  const Vec<4>& step(double dt, const MeasurementT<4>& m, const GripperReference& r) override {
    steps.push_back({dt, m, r});
    const Vec<4>& u = c_.step(dt, m, r);
    commands.push_back(u);
    return u;
  }
  ControllerFault fault() const override { return c_.fault(); }
  std::string name() const override { return c_.name(); }
  const SignalSet& signals() const override { return c_.signals(); }
  int n() const override { return 4; }
  unsigned reads() const override { return c_.reads(); }
  struct Step {
    double dt;
    MeasurementT<4> m;
    GripperReference r;
  };
  MeasurementT<4> reset_at;
  std::vector<Step> steps;
  std::vector<Vec<4>> commands;

 private:
  GripperControllerT& c_;
};

std::unique_ptr<GripperControllerT> shapedLocked() {
  ShapedLockedGains g;
  g.use_camera_tips = true;
  g.p_max = 1.5;
  return makeGripperController("shaped-locked", FingerModelT<2>::thesis(), FingerModelT<2>::thesis(), GripperFrame{},
                               g);
}

rt::RigLoopConfig gripperTipConfig(double max_age_s) {
  rt::RigLoopConfig c = testLoopConfig();
  for (int i = 0; i < 4; ++i) c.segment[i] = testSegment(i);  // the gripper on channels 0-3
  c.tip_max_age_s = max_age_s;
  c.tip_on_stale = rt::RigLoopConfig::TipStaleReaction::Vent;
  return c;
}

/// Frames with all four channels: angles 0.40 .. 0.60 rad, chambers at 0 bar.
std::vector<rt::ScriptedMessage> fourChannels(const BoardScript& b) {
  std::vector<rt::ScriptedMessage> s = b.build();
  for (rt::ScriptedMessage& m : s)
    if (auto* f = std::get_if<io::SensorFrame>(&m.message.payload)) f->flex = {2448, 2498, 2598, 2648};
  return s;
}

void holdReference(double, GripperReference& r) {
  r = GripperReference{};
  r.xL = Vec2(0.0025, 0.128);
  r.xE = Vec2(0.099, 0.0);
}

struct TipRun {
  rt::RunSummary summary;
  std::vector<rt::SentMessage> sent;
  std::exception_ptr error;
  std::uint64_t datagrams = 0;
};

TipRun runGripperTips(Seen& ctrl, std::vector<int> camera_fingers, int frames, double seconds, double max_age_s,
                      int receiver_fingers = 2) {
  const BoardScript b(int(seconds * 1000) + 20);
  rt::SteppedClock stepped(b.start_ns - 2 * kMs);
  rt::ReplayTransport link(stepped, fourChannels(b));
  io::TipReceiver tips("127.0.0.1:0", 0, receiver_fingers);
  CameraClock clock(stepped, tips.port(), std::move(camera_fingers), frames);
  record::Layout layout = rt::rigLayout(rt::LogSpace::Gripper, ctrl.signals().names());
  layout.groups |= record::kTipSample;
  rt::LogWriter log("", layout);
  rt::RigLoop loop(link, gripperTipConfig(max_age_s), log, &clock);
  loop.setTipSource(&tips);
  std::atomic<bool> stop{false};
  TipRun out;
  try {
    loop.run(ctrl, holdReference, seconds, stop);
  } catch (...) {
    out.error = std::current_exception();
  }
  out.summary = loop.summary();
  out.sent = link.sent();
  out.datagrams = clock.sent;
  return out;
}

std::string errorOf(const TipRun& r) {
  if (!r.error) return "";
  try {
    std::rethrow_exception(r.error);
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace

TEST(RigLoopGripperTips, TheGripperRunHandsEachFingerItsCameraTipFromTheUdpStream) {
  auto inner = shapedLocked();
  ASSERT_TRUE(inner->reads() & kSignalTip);  // use_camera_tips: it reads the tips
  Seen ctrl(*inner);
  const TipRun r = runGripperTips(ctrl, {0, 1}, 20, 0.4, 0.1);
  ASSERT_FALSE(r.error) << errorOf(r);
  ASSERT_EQ(r.summary.fault, rt::Fault::None) << r.summary.fault_message;
  EXPECT_EQ(r.summary.tip.malformed + r.summary.tip.foreign_finger + r.summary.tip.out_of_order, 0u);
  ASSERT_GT(ctrl.steps.size(), 300u);

  // Every tip the controller saw is a datagram of its finger, bit for bit (the float's value),
  // no newer than what had been sent by that period, with its capture time carried onto the
  // measurement clock: m.t minus (the period's wake-up - capture time) on the host clock.
  std::set<std::uint32_t> frames_seen[2];
  for (const Seen::Step& s : ctrl.steps) {
    const long k = std::lround(s.m.t * 1e3);        // board frame k (board time k ms) ...
    const std::int64_t wake = kStart + (k + 1) * kMs;  // ... is read at the wake-up after it
    for (int f = 0; f < 2; ++f) {
      const TipSample& tip = s.m.tips[std::size_t(f)];
      if (!tip.valid) continue;
      const io::TipSample sent = cameraTip(f, tip.seq);
      EXPECT_LE(kStart + std::int64_t(tip.seq) * kFramePeriod + kLatency, wake) << "finger " << f + 1;
      EXPECT_EQ(tip.x.x(), double(sent.x)) << "finger " << f + 1 << " frame " << tip.seq;
      EXPECT_EQ(tip.x.y(), double(sent.y)) << "finger " << f + 1 << " frame " << tip.seq;
      EXPECT_NEAR(tip.t, s.m.t - (wake / 1000 - std::int64_t(sent.capture_time_us)) * 1e-6, 1e-12);
      frames_seen[f].insert(tip.seq);
    }
    for (std::size_t f = 2; f < std::size_t(kMaxFingers); ++f) EXPECT_FALSE(s.m.tips[f].valid);
  }
  EXPECT_GE(frames_seen[0].size(), 10u);
  EXPECT_GE(frames_seen[1].size(), 10u);

  // The controller used them: a second one stepped on exactly these measurements commands the
  // same, bit for bit; stepped on them without the tips, it commands otherwise.
  auto twin = shapedLocked(), blind = shapedLocked();
  twin->reset(ctrl.reset_at);
  blind->reset(ctrl.reset_at);
  double differs = 0.0;
  for (std::size_t k = 0; k < ctrl.steps.size(); ++k) {
    const Seen::Step& s = ctrl.steps[k];
    ASSERT_EQ(twin->step(s.dt, s.m, s.r), ctrl.commands[k]) << "step " << k;
    MeasurementT<4> no_tips = s.m;
    no_tips.tips.fill(TipSample{});
    differs = std::max(differs, (blind->step(s.dt, no_tips, s.r) - ctrl.commands[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(differs, 1e-6);
}

TEST(RigLoopGripperTips, AFingerWhoseTipsNeverComeVentsOnTheTipWatchdogNamingIt) {
  auto inner = shapedLocked();
  Seen ctrl(*inner);
  const double max_age = 0.05;
  const TipRun r = runGripperTips(ctrl, {0}, 20, 0.4, max_age);  // finger 1's tips only
  ASSERT_TRUE(r.error);
  EXPECT_THROW(std::rethrow_exception(r.error), rt::TipStale);
  EXPECT_EQ(r.summary.fault, rt::Fault::TipStale);
  EXPECT_NE(r.summary.fault_message.find("finger 2: no valid tip for"), std::string::npos) << r.summary.fault_message;
  EXPECT_NE(r.summary.fault_message.find("none received since the start"), std::string::npos);
  EXPECT_GT(r.summary.tip.accepted, 0u);  // finger 1's did arrive
  // vented once finger 2 had gone without a tip for max_age since the loop started (the first
  // command goes out one period after the start: the first frame's)
  std::int64_t first_command = -1, vent = -1;
  for (const rt::SentMessage& m : r.sent) {
    if (first_command < 0 && std::holds_alternative<io::ValveCommand>(m.message.payload)) first_command = m.at_ns;
    if (vent < 0 && std::holds_alternative<io::Vent>(m.message.payload)) vent = m.at_ns;
  }
  ASSERT_GT(first_command, 0);
  ASSERT_GT(vent, first_command);
  EXPECT_GE(vent - first_command, std::int64_t(max_age * 1e9) - 2 * kMs);
  EXPECT_LE(vent - first_command, std::int64_t(max_age * 1e9) + kMs);
  for (const Seen::Step& s : ctrl.steps) EXPECT_FALSE(s.m.tips[1].valid);
}

TEST(RigLoopGripperTips, ATipSourceOfOneFingerIsRefusedForTheGripperBeforeAnythingIsSent) {
  auto inner = shapedLocked();
  Seen ctrl(*inner);
  const TipRun r = runGripperTips(ctrl, {0}, 5, 0.05, 0.1, /*receiver_fingers=*/1);
  ASSERT_TRUE(r.error);
  EXPECT_NE(errorOf(r).find("the tip source serves 1 finger(s)"), std::string::npos) << errorOf(r);
  EXPECT_TRUE(r.sent.empty());
  EXPECT_TRUE(ctrl.steps.empty());
}
