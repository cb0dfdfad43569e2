// The gripper's offline twin: softgrip-rig's gripper run (RigLoop over the protocol, four
// channels, one supervisor, the take-over of a grasp in hand) and the grasp simulator given
// the rig's signal path (calibration counts, supervisor, valve counts, take-over) step the same
// shaped-and-locked controller on the same gripper rig and seeds, and give the same commands
// to the last bit, and records that agree in every common column. The board is the gripper
// rig behind the protocol in-process, on a stepped host clock, so the comparison is exact.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "one_period_fixture.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/grasp_loop.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"
#include "softgrip/plant/gripper_rig.hpp"
#include "softgrip/rt/rig_loop.hpp"
#include "softgrip/rt/supervisor.hpp"

using namespace softgrip;

namespace {

constexpr std::int64_t kStart = test::kOnePeriodStart, kPeriod = test::kOnePeriodNs;
constexpr int kSegments = 4;

GripperRigConfig rigConfig() {
  GripperRigConfig c;
  c.finger[0].seed = 5;
  c.finger[1].seed = 6;
  return c;
}

}  // namespace

TEST(OnePeriod, TheGrippersRigRunAndItsOfflineTwinAgreeToTheLastBit) {
  std::vector<io::SegmentCalibration> seg;
  for (int i = 0; i < kSegments; ++i) seg.push_back(test::segmentOnChannel(i));
  const Vec<4> q0(1.0, 1.4, 1.0, 1.4), p0(1.0, 1.2, 1.0, 1.2);  // a grasp in hand
  const auto reference = thesisGraspReference();
  const FingerModelT<2> f = FingerModelT<2>::thesis();
  constexpr int kPeriods = 1500;

  // 1. softgrip-rig's gripper run over the protocol, the gripper rig as a four-channel board
  GripperRig rig_a(f, f, rigConfig());
  rig_a.reset(q0);
  rig_a.reset(q0, rig_a.objectPose(), p0);
  rig_a.setCommand(p0);
  ShapedLockedController ctrl_a(f, f, GripperFrame{}, shapedLockedThesisGains());
  rt::SteppedClock clock(kStart - 2 * kPeriod);
  test::SteppedBoard<GripperRig, 4> board(clock, rig_a, seg);
  rt::RigLoopConfig cfg;
  for (int i = 0; i < kSegments; ++i) cfg.segment[i] = seg[std::size_t(i)];
  const std::string log_path = ::testing::TempDir() + "one_period_gripper.csv";
  rt::LogWriter log(log_path, ctrl_a.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(board, cfg, log, &clock);
  std::atomic<bool> stop{false};
  loop.run(ctrl_a, [&reference](double t, GripperReference& r) { reference->evaluate(t, r); },
           kPeriods * 1e-3 + 0.01, stop);
  ASSERT_EQ(loop.summary().fault, rt::Fault::None) << loop.summary().fault_message;

  // 2. the grasp simulator with the rig's signal path and take-over (the gripper's offline twin)
  GripperRig rig_b(f, f, rigConfig());
  ShapedLockedController ctrl_b(f, f, GripperFrame{}, shapedLockedThesisGains());
  rt::SupervisorT<4> sup(seg.data(), cfg.rate_limit_bar_per_s);
  GraspLoopOptions path = apps::rigSignalPathOf<4, GripperReference>(seg.data(), kSegments, sup);
  path.take_over = true;
  const GraspLog sim = simulateGrasp(rig_b, ctrl_b, *reference, kPeriods * 1e-3, q0, &p0, path);

  ASSERT_GE(board.commands.size(), static_cast<std::size_t>(kPeriods));
  for (int k = 0; k < kPeriods; ++k)
    for (int i = 0; i < kSegments; ++i)
      ASSERT_EQ(board.commands[std::size_t(k)][std::size_t(seg[std::size_t(i)].valve.channel)],
                seg[std::size_t(i)].valve.toCounts(sim.p_cmd(k, i)))
          << "command " << k << ", segment " << i;
  // not a trivial run: the take-over started from the chambers (not from 0 bar) and the
  // controller then moved the commands away from them
  EXPECT_GT(sim.p_cmd(0, 1), 1.0);
  double moved = 0;
  for (int k = 0; k < kPeriods; ++k) moved = std::max(moved, (sim.p_cmd.row(k) - p0.transpose()).cwiseAbs().maxCoeff());
  EXPECT_GT(moved, 0.1);

  // 3. the records agree in every column both have
  log.close();
  const int common = test::compareCommonColumns(test::readRecordCsv(log_path), toRecord(sim), kPeriods);
  // q, p, p_cmd (4 each), the gripper reference's 12, fault and the controller's signals
  EXPECT_EQ(common, 12 + 12 + 1 + ctrl_a.signals().size());
}
