// A three-finger hand through the rig's loop and through its offline twin: softgrip-rig's
// RigLoop over protocol v2 with six channels (admission, calibration counts, one supervisor
// for the six chambers, valve counts) and the closed-loop simulator given the rig's signal
// path step the same fingerwise controller on the same hand rig and seeds, and give the same
// commands to the last bit, and records that agree in every common column. The board is the
// hand rig behind the protocol in-process, on a stepped host clock, so the comparison is exact.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <vector>

#include "one_period_fixture.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/fingerwise_controller.hpp"
#include "softgrip/control/pid_controller.hpp"
#include "softgrip/control/run_record.hpp"
#include "softgrip/plant/hand_rig.hpp"
#include "softgrip/rt/rig_loop.hpp"
#include "softgrip/rt/supervisor.hpp"

using namespace softgrip;

namespace {

constexpr std::int64_t kStart = test::kOnePeriodStart, kPeriod = test::kOnePeriodNs;
constexpr int kFingers = 3, kSegments = 6;

// Segment i on board channel 5 - i (not the identity: a mix-up of segment and channel shows).
io::SegmentCalibration segment(int i) { return test::segmentOnChannel(kSegments - 1 - i); }

HandModelT<2> hand() {
  FingerModelT<2> b = FingerModelT<2>::thesis();
  b.stiffness *= 1.3;
  b.length *= 0.9;
  return HandModelT<2>({FingerModelT<2>::thesis(), b, FingerModelT<2>::thesis()}, HandFrame::opposed(2, 1, 0.12));
}

FingerwiseControllerT<2> controller() {
  std::vector<std::unique_ptr<ControllerT<2>>> c;
  for (int i = 0; i < kFingers; ++i) c.push_back(std::make_unique<PidControllerT<2>>(hand().finger(i).alpha));
  return FingerwiseControllerT<2>(std::move(c));
}

}  // namespace

TEST(OnePeriod, AThreeFingerHandOnTheRigAndItsOfflineTwinAgreeToTheLastBit) {
  std::vector<io::SegmentCalibration> seg;
  for (int i = 0; i < kSegments; ++i) seg.push_back(segment(i));
  Vec<Dynamic> offset(kSegments), amplitude(kSegments), omega(kSegments), phase(kSegments);
  offset << 0.8, 0.7, 0.6, 0.9, 0.7, 0.5;
  amplitude << 0.3, 0.3, 0.2, 0.3, 0.25, 0.2;
  omega << 2.0, 2.0, 3.0, 1.5, 2.5, 2.0;
  phase << 0.0, 1.57, 0.3, 0.0, 1.0, 2.0;
  const SinusoidReferenceT<Dynamic> ref(offset, amplitude, omega, phase);
  constexpr int kPeriods = 2000;

  // 1. softgrip-rig's loop over the protocol, the hand rig as a six-channel board
  HandRigT<2> rig_a(hand(), HandRigConfig{});
  FingerwiseControllerT<2> ctrl_a = controller();
  rt::SteppedClock clock(kStart - 2 * kPeriod);
  test::SteppedBoard<HandRigT<2>, Dynamic> board(clock, rig_a, seg, kSegments);
  rt::RigLoopConfig cfg;
  for (int i = 0; i < kSegments; ++i) cfg.segment[i] = seg[std::size_t(i)];
  record::Layout layout{kFingers, kSegments / kFingers, record::Space::Joint, record::kRigTiming,
                        ctrl_a.signals().names()};
  const std::string log_path = ::testing::TempDir() + "one_period_hand.csv";
  rt::LogWriter log(log_path, layout);
  rt::RigLoop loop(board, cfg, log, &clock);
  std::atomic<bool> stop{false};
  loop.run(ctrl_a, [&ref](double t, ReferenceT<Dynamic>& r) { ref.evaluate(t, r); },
           rt::RunOptions{kFingers, kPeriods * 1e-3 + 0.01, &stop});
  ASSERT_EQ(loop.summary().fault, rt::Fault::None) << loop.summary().fault_message;

  // 2. the closed-loop simulator with the rig's signal path (the offline twin)
  HandRigT<2> rig_b(hand(), HandRigConfig{});
  FingerwiseControllerT<2> ctrl_b = controller();
  rt::SupervisorT<Dynamic> sup(seg.data(), cfg.rate_limit_bar_per_s, kSegments, kSegments / kFingers);
  const ClosedLoopOptionsT<Dynamic> path = apps::rigSignalPathOf<Dynamic>(seg.data(), kSegments, sup);
  const ClosedLoopLog sim =
      simulateClosedLoop<Dynamic>(rig_b, ctrl_b, ref, kPeriods * 1e-3, Vec<Dynamic>::Zero(kSegments), path);

  ASSERT_GE(board.commands.size(), static_cast<std::size_t>(kPeriods));
  for (int k = 0; k < kPeriods; ++k)
    for (int i = 0; i < kSegments; ++i)
      ASSERT_EQ(board.commands[std::size_t(k)][std::size_t(seg[std::size_t(i)].valve.channel)],
                seg[std::size_t(i)].valve.toCounts(sim.p_cmd(k, i)))
          << "command " << k << ", segment " << i;
  // not a trivial run: every finger moved and the slope limit bound at the start
  for (int i = 0; i < kSegments; ++i) EXPECT_GT(sim.q.col(i).maxCoeff(), 0.5) << "segment " << i;
  EXPECT_LT(sim.p_cmd(5, 0), 0.2);

  // 3. the records: the rig's file, read back as text, and the twin's table agree bit for bit
  // in every column both have (time aside: the rig's is host time since the loop started)
  log.close();
  const test::RecordCsv rig_rec = test::readRecordCsv(log_path);
  const int common = test::compareCommonColumns(rig_rec, toRecord(sim), kPeriods);
  // q, p, p_cmd (6 each), qd, dqd, ddqd (6 each), fault and the three PIDs' signals
  EXPECT_EQ(common, 18 + 18 + 1 + ctrl_a.signals().size());
  EXPECT_NE(rig_rec.col("q_f3_s2"), rig_rec.names.size());
}

TEST(OnePeriod, AHandRunRefusesSharedChannelsAndAControllerOfAnotherShape) {
  std::vector<io::SegmentCalibration> seg;
  for (int i = 0; i < kSegments; ++i) seg.push_back(segment(i));
  seg[4].valve.channel = seg[1].valve.channel;  // finger 3 segment 1 on finger 1 segment 2's valve
  rt::SteppedClock clock(kStart - 2 * kPeriod);
  HandRigT<2> rig(hand(), HandRigConfig{});
  test::SteppedBoard<HandRigT<2>, Dynamic> board(clock, rig, seg, kSegments);
  rt::RigLoopConfig cfg;
  for (int i = 0; i < kSegments; ++i) cfg.segment[i] = seg[std::size_t(i)];
  FingerwiseControllerT<2> c = controller();
  rt::LogWriter log("", record::Layout{kFingers, 2, record::Space::Joint, record::kRigTiming, c.signals().names()});
  rt::RigLoop loop(board, cfg, log, &clock);
  std::atomic<bool> stop{false};
  const rt::HandReferenceFn zero = [](double, ReferenceT<Dynamic>& r) { r.q.setZero(); };
  try {
    loop.run(c, zero, 0.1, stop);  // (K: the controller's three fingers)
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("finger 1 segment 2, finger 3 segment 1) share valve channel"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(board.commands.empty());
  try {  // a run of 4 fingers for a controller of 3
    loop.run(c, zero, rt::RunOptions{4, 0.1, &stop});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drives 3 finger(s) (6 segments), not the 4 of the run"), std::string::npos)
        << e.what();
  }
}
