#include <gtest/gtest.h>

#include "test_helpers.hpp"

using namespace softgrip;
using softgrip::test::measurement;
using softgrip::test::reference;

namespace {
const Vec2 kAlpha(0.076, 0.062);
}

TEST(PidController, DefaultsAreTable42WithKdPerSegment) {
  PidController2 c(kAlpha);
  const Vec2 q(0.5, 0.4), dq(0.1, -0.2), qd(0.6, 0.3), dqd(0.0, 0.0);
  c.reset(measurement(0.0, q, &dq));
  const Vec2 p = c.step(1e-3, measurement(0.0, q, &dq), reference(qd, dqd));
  // First step: integral still 0, so tau = kp e + kd (dq_d - dq) with kd = (0.004, 0.0005).
  const double tau0 = 0.03 * 0.1 + 0.004 * (0.0 - 0.1);
  const double tau1 = 0.03 * -0.1 + 0.0005 * (0.0 + 0.2);
  EXPECT_NEAR(c.torque()[0], tau0, 1e-15);
  EXPECT_NEAR(c.torque()[1], tau1, 1e-15);
  EXPECT_NEAR(p[0], tau0 / 0.076, 1e-14);
  EXPECT_EQ(p[1], 0.0);  // negative torque: the chamber cannot pull
}

TEST(PidController, IntegralOfAConstantErrorGrowsLinearly) {
  PidGains g;
  g.kp = Eigen::VectorXd::Constant(1, 0.0);
  g.kd = Eigen::VectorXd::Constant(1, 0.0);
  PidController2 c(kAlpha, g);
  const Vec2 q(0.2, 0.2), zero = Vec2::Zero();
  c.reset(measurement(0.0, q, &zero));
  const double dt = 1e-3;
  for (int k = 0; k < 100; ++k) c.step(dt, measurement(k * dt, q, &zero), reference(Vec2(0.3, 0.3)));
  // tau_k uses the integral of the k previous periods: 1.2 * 0.1 * 99 dt.
  EXPECT_NEAR(c.torque()[0], 1.2 * 0.1 * 99 * dt, 1e-12);
  EXPECT_NEAR(c.integral()[1], 0.1 * 100 * dt, 1e-12);
}

TEST(PidController, IntegratorHoldsWhileTheCommandIsClipped) {
  PidController2 c(kAlpha);
  const Vec2 q(0.0, 0.0), zero = Vec2::Zero();
  c.reset(measurement(0.0, q, &zero));
  const double dt = 1e-3;
  // An unreachable reference: the command sits at p_max with integral kept where it was
  // when the command first clipped (conditional integration).
  double integral_at_clip = -1.0;
  for (int k = 0; k < 5000; ++k) {
    const Vec2 p = c.step(dt, measurement(k * dt, q, &zero), reference(Vec2(3.0, 3.0)));
    EXPECT_LE(p.maxCoeff(), 2.0);
    if (integral_at_clip < 0.0 && p[0] == 2.0) integral_at_clip = c.integral()[0];
  }
  ASSERT_GE(integral_at_clip, 0.0);
  EXPECT_NEAR(c.integral()[0], integral_at_clip, 3.0 * dt);
  // Once the error reverses, the command leaves the bound at once (no wound-up integral).
  const Vec2 p = c.step(dt, measurement(5.0, Vec2(0.5, 0.5), &zero), reference(Vec2(0.4, 0.4)));
  EXPECT_LT(p[0], 2.0);
}

TEST(PidController, NonFiniteMeasurementCommandsZeroAndReportsTheFault) {
  PidController2 c(kAlpha);
  const Vec2 zero = Vec2::Zero();
  c.reset(measurement(0.0, Vec2(0.1, 0.1), &zero));
  c.step(1e-3, measurement(0.0, Vec2(0.1, 0.1), &zero), reference(Vec2(0.8, 0.8)));
  const Vec2 integral = c.integral();
  const Vec2 p = c.step(1e-3, measurement(1e-3, Vec2(std::nan(""), 0.1)), reference(Vec2(0.8, 0.8)));
  EXPECT_EQ(p, Vec2::Zero());
  EXPECT_EQ(c.fault(), ControllerFault::NonFiniteMeasurement);
  EXPECT_EQ(c.integral(), integral);  // state untouched by the bad sample
  const Vec2 p2 = c.step(1e-3, measurement(2e-3, Vec2(0.1, 0.1), &zero),
                         reference(Vec2(0.8, std::numeric_limits<double>::infinity())));
  EXPECT_EQ(p2, Vec2::Zero());
  EXPECT_EQ(c.fault(), ControllerFault::NonFiniteReference);
  const Vec2 p3 = c.step(1e-3, measurement(3e-3, Vec2(0.1, 0.1), &zero), reference(Vec2(0.8, 0.8)));
  EXPECT_EQ(c.fault(), ControllerFault::Ok);
  EXPECT_GT(p3[0], 0.0);
}

// step() must not allocate (controller.hpp), for the fixed size and for Dynamic.
TEST(PidController, StepDoesNotAllocate) {
  PidController2 fixed(kAlpha);
  EXPECT_EQ(softgrip::test::allocationsInSteps<2>(fixed), 0);
  const Eigen::VectorXd alpha = kAlpha;
  PidController dynamic(alpha);
  EXPECT_EQ(softgrip::test::allocationsInSteps<Dynamic>(dynamic), 0);
}

TEST(PidController, RefusesAGainVectorOfTheWrongSize) {
  PidGains g;
  g.kp = Eigen::VectorXd::Constant(3, 0.03);
  EXPECT_THROW(PidController2(kAlpha, g), std::invalid_argument);
}
