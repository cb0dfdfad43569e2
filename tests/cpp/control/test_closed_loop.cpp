#include <gtest/gtest.h>

#include "softgrip/control/constant_pressure_controller.hpp"
#include "test_helpers.hpp"

using namespace softgrip;


TEST(ClosedLoop, WithAConstantCommandMatchesTheOpenLoopSimulation) {
  const FingerModel2 truth = FingerModel2::thesis();
  IdealRig2 rig(truth);
  ConstantPressureController2 c(Vec2(0.8, 0.5));
  SinusoidReference2 ref(Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  const auto log = simulateClosedLoop<2>(rig, c, ref, 0.5, Vec2(0.1, 0.2));
  ASSERT_EQ(log.t.size(), 500);
  Eigen::MatrixXd P(500, 2);
  P.col(0).setConstant(0.8);
  P.col(1).setConstant(0.5);
  const Trajectory tr = simulateOpenLoop<2>(truth, Vec2(0.1, 0.2), Vec2::Zero(), P,
                                            Eigen::MatrixXd(), 1e-3, rig.substeps(), Method::Rk4);
  for (Eigen::Index k = 0; k < 500; k += 50) {
    EXPECT_NEAR(log.t[k], tr.t[k], 1e-12);
    EXPECT_NEAR(log.q(k, 0), tr.q(k, 0), 1e-12);
    EXPECT_NEAR(log.q(k, 1), tr.q(k, 1), 1e-12);
  }
  EXPECT_EQ(log.p_cmd(10, 0), 0.8);
}

TEST(ClosedLoop, PidTracksTheThesisPidReferenceOnTheExactModel) {
  IdealRig2 rig(FingerModel2::thesis());
  PidController2 c(FingerModel2::thesis().alpha);
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(3.0, 3.0), Vec2(0.0, 1.57));
  const auto log = simulateClosedLoop<2>(rig, c, ref, 8.0, Vec2(0.0, 0.0));
  EXPECT_TRUE(log.q.allFinite());
  const Eigen::MatrixXd e = (log.q - log.jointReference()).bottomRows(4000);
  EXPECT_LT(softgrip::test::rms(e.col(0)), 0.1);
  EXPECT_LT(softgrip::test::rms(e.col(1)), 0.1);
  EXPECT_EQ(log.signal_names.size(), std::size_t(log.signals.cols()));
}

TEST(ClosedLoop, RefusesMismatchedSizes) {
  IdealRig2 rig(FingerModel2::thesis());
  PidController2 c(FingerModel2::thesis().alpha);
  SinusoidReference2 ref(Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  EXPECT_THROW(simulateClosedLoop<2>(rig, c, ref, -1.0, Vec2::Zero()), std::invalid_argument);
}

// ROS2 (one step per period) and sub-stepped RK4 integrate the same closed loop: they must
// agree to the accuracy of a second-order method at h = 1 ms.
TEST(ClosedLoop, Ros2PlantAgreesWithRk4Plant) {
  IdealRigConfig cfg;
  IdealRig2 rk4(FingerModel2::thesis(), cfg);
  cfg.integrator = Method::Ros2;
  IdealRig2 ros2(FingerModel2::thesis(), cfg);
  EXPECT_EQ(ros2.substeps(), 1);
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
  AdaptiveSlidingController2 a(FingerModel2::thesis()), b(FingerModel2::thesis());
  const auto la = simulateClosedLoop<2>(rk4, a, ref, 3.0, Vec2(0.5, 0.5));
  const auto lb = simulateClosedLoop<2>(ros2, b, ref, 3.0, Vec2(0.5, 0.5));
  EXPECT_LT((la.q - lb.q).cwiseAbs().maxCoeff(), 2e-3);
}

TEST(ControllerFactory, BuildsControllersByNameAndRefusesUnknownNames) {
  const FingerModel2 m = FingerModel2::thesis();
  EXPECT_EQ(makeController<2>("pid", m)->name(), "pid");
  EXPECT_EQ(makeController<2>("adaptive_sliding", m)->name(), "adaptive_sliding");
  try {
    makeController<2>("lqr", m);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("adaptive_sliding"), std::string::npos) << e.what();
  }
}

namespace {
// Heap allocations of one closed-loop run of `seconds` with an adaptive controller.
template <int N>
long closedLoopAllocations(double seconds) {
  const FingerModelT<N> truth = FingerModelT<N>::thesis();
  IdealRigT<N> rig(truth);
  AdaptiveSlidingControllerT<N> c(truth);
  const Vec<N> c2 = Vec<N>::Constant(2, 2.0);
  SinusoidReferenceT<N> ref(Vec<N>::Constant(2, 0.8), Vec<N>::Constant(2, 0.4), c2,
                            Vec<N>::Zero(2));
  const Vec<N> q0 = Vec<N>::Zero(2);
  return softgrip::test::heapAllocationsDuring(
      [&] { simulateClosedLoop<N>(rig, c, ref, seconds, q0); });
}
}  // namespace

// The log's matrices are sized once before the loop: a longer run allocates exactly as often
// as a shorter one (a per-period allocation anywhere in the loop, the rig or the controller
// would add 500 or more).
TEST(ClosedLoop, AllocatesNothingPerPeriodForFixedAndDynamicSize) {
  EXPECT_EQ(closedLoopAllocations<2>(1.0), closedLoopAllocations<2>(0.5));
  EXPECT_EQ(closedLoopAllocations<Dynamic>(1.0), closedLoopAllocations<Dynamic>(0.5));
}
