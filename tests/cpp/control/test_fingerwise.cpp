// A hand run through the one closed-loop simulator: a three-finger hand under fingerwise PID
// must be, to the bit, three single-finger closed loops (the fingers do not touch), and a
// fault on one finger vents the hand.
#include <gtest/gtest.h>

#include <cmath>

#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/fingerwise_controller.hpp"
#include "softgrip/control/pid_controller.hpp"
#include "softgrip/plant/hand_rig.hpp"
#include "../heap_allocations.hpp"

using namespace softgrip;

namespace {

std::vector<FingerModelT<2>> threeFingers() {
  FingerModelT<2> b = FingerModelT<2>::thesis();
  b.stiffness *= 1.4;
  b.length *= 0.85;
  FingerModelT<2> c = FingerModelT<2>::thesis();
  c.alpha *= 0.8;
  return {FingerModelT<2>::thesis(), b, c};
}

FingerwiseControllerT<2> fingerwisePid(const std::vector<FingerModelT<2>>& f) {
  std::vector<std::unique_ptr<ControllerT<2>>> c;
  for (const auto& m : f) c.push_back(std::make_unique<PidControllerT<2>>(m.alpha));
  return FingerwiseControllerT<2>(std::move(c));
}

}  // namespace

TEST(Fingerwise, AThreeFingerHandIsThreeSingleFingerClosedLoopsToTheBit) {
  const auto fingers = threeFingers();
  const HandModelT<2> hand(fingers, HandFrame::opposed(2, 1, 0.12));
  HandRigT<2> rig(hand, HandRigConfig{});
  FingerwiseControllerT<2> controller = fingerwisePid(fingers);
  Vec<Dynamic> offset(6), amplitude(6), omega(6), phase(6), q0(6);
  offset << 0.6, 0.5, 0.7, 0.4, 0.5, 0.6;
  amplitude << 0.3, 0.2, 0.25, 0.3, 0.2, 0.1;
  omega << 2.0, 3.0, 2.5, 2.0, 1.5, 3.5;
  phase << 0.0, 1.0, 0.5, 0.2, 0.0, 1.5;
  q0 << 0.1, 0.0, 0.2, 0.1, 0.0, 0.3;
  const SinusoidReferenceT<Dynamic> reference(offset, amplitude, omega, phase);
  const ClosedLoopLog log = simulateClosedLoop<Dynamic>(rig, controller, reference, 1.0, q0);
  ASSERT_EQ(log.q.cols(), 6);
  ASSERT_EQ(log.tip.cols(), 6);
  EXPECT_EQ(log.signal_names.front().rfind("f1_", 0), 0u) << log.signal_names.front();

  const HandRigConfig used = HandRigConfig{}.resolved(3);
  for (int i = 0; i < 3; ++i) {
    VirtualRigT<2> alone(fingers[std::size_t(i)], used.finger[std::size_t(i)]);
    PidControllerT<2> pid(fingers[std::size_t(i)].alpha);
    const SinusoidReferenceT<2> ri(offset.segment<2>(2 * i), amplitude.segment<2>(2 * i), omega.segment<2>(2 * i),
                                   phase.segment<2>(2 * i));
    const ClosedLoopLog one = simulateClosedLoop<2>(alone, pid, ri, 1.0, Vec<2>(q0.segment<2>(2 * i)));
    EXPECT_EQ(log.q.middleCols(2 * i, 2), one.q) << "finger " << i + 1;
    EXPECT_EQ(log.p_cmd.middleCols(2 * i, 2), one.p_cmd) << "finger " << i + 1;
    EXPECT_EQ(log.signals.middleCols(i * pid.signals().size(), pid.signals().size()), one.signals)
        << "finger " << i + 1;
  }
  // And the controller did its job: every finger follows its reference (PID on the rig).
  const Eigen::MatrixXd e = (log.q - log.jointReference()).bottomRows(500);
  for (int j = 0; j < 6; ++j) EXPECT_LT(std::sqrt(e.col(j).squaredNorm() / 500.0), 0.1) << "segment " << j;
}

TEST(Fingerwise, AFaultOnOneFingerZeroesTheWholeHand) {
  const auto fingers = threeFingers();
  FingerwiseControllerT<2> c = fingerwisePid(fingers);
  MeasurementT<Dynamic> m;
  m.q = Vec<Dynamic>::Constant(6, 0.1);
  m.p = m.dq = Vec<Dynamic>::Zero(6);
  c.reset(m);
  ReferenceT<Dynamic> r{Vec<Dynamic>::Constant(6, 0.8), Vec<Dynamic>::Zero(6), Vec<Dynamic>::Zero(6)};
  // The hand's step allocates nothing, for the fixed-size and the dynamic fingers alike.
  EXPECT_EQ(test::heapAllocationsDuring([&] { c.step(1e-3, m, r); }), 0);
  EXPECT_GT(c.step(1e-3, m, r).minCoeff(), 0.0);
  EXPECT_EQ(c.fault(), ControllerFault::Ok);
  r.q[3] = NAN;  // finger 2, segment 2
  EXPECT_EQ(c.step(1e-3, m, r), Vec<Dynamic>::Zero(6));
  EXPECT_EQ(c.fault(), ControllerFault::NonFiniteReference);
  r.q[3] = 0.8;
  EXPECT_GT(c.step(1e-3, m, r).minCoeff(), 0.0);
  EXPECT_EQ(c.fault(), ControllerFault::Ok);
}

TEST(Fingerwise, RefusesFingersOfDifferentSizesAndAWrongMeasurement) {
  PidGains scalar;
  scalar.kd = Eigen::VectorXd::Constant(1, 0.004);
  std::vector<std::unique_ptr<ControllerT<Dynamic>>> c;
  c.push_back(std::make_unique<PidControllerT<Dynamic>>(Vec<Dynamic>::Constant(2, 0.1), scalar));
  c.push_back(std::make_unique<PidControllerT<Dynamic>>(Vec<Dynamic>::Constant(3, 0.1), scalar));
  EXPECT_THROW(FingerwiseControllerT<Dynamic>(std::move(c)), std::invalid_argument);
  FingerwiseControllerT<2> ok = fingerwisePid(threeFingers());
  MeasurementT<Dynamic> m;
  m.q = m.p = Vec<Dynamic>::Zero(4);
  EXPECT_THROW(ok.reset(m), std::invalid_argument);
}
