// Virtual rig: each effect checked against an independent computation (analytic lag and
// filter responses, the static equilibrium of eq. 3-19, the penalty law).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "../heap_allocations.hpp"
#include "softgrip/plant/virtual_rig.hpp"

using namespace softgrip;

namespace {

VirtualRigConfig quietConfig() {
  VirtualRigConfig c;
  c.flex_noise = 0.0;
  c.flex_quantum = 0.0;
  c.pressure_noise = 0.0;
  return c;
}

}  // namespace

TEST(VirtualRig, SameSeedGivesSameLogAndAnotherSeedDiffers) {
  auto run = [](std::uint64_t seed) {
    VirtualRigConfig c;
    c.seed = seed;
    VirtualRig2 rig(FingerModel2::thesis(), c);
    rig.reset(Vec<2>::Zero());
    rig.setCommand(Vec<2>(1.0, 0.5));
    Eigen::MatrixXd log(200, 4);
    for (int k = 0; k < 200; ++k) {
      rig.advance();
      log.row(k) << rig.measurement().q.transpose(), rig.measurement().p.transpose();
    }
    return log;
  };
  const Eigen::MatrixXd a = run(7), b = run(7), c = run(8);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 0.0);
}

TEST(VirtualRig, ChamberPressureFollowsFirstOrderLagAnalytically) {
  VirtualRigConfig c = quietConfig();
  c.rate_limit = 1e6;  // no slew limit: pure lag
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  rig.setCommand(Vec<2>(1.0, 1.0));
  for (int k = 0; k < 40; ++k) rig.advance();
  const double t = rig.time();
  EXPECT_NEAR(rig.chamberPressure()[0], 1.0 - std::exp(-t / 0.03), 1e-12);
  EXPECT_NEAR(rig.chamberPressure()[1], 1.0 - std::exp(-t / 0.05), 1e-12);
  EXPECT_NEAR(rig.measurement().p[1], rig.chamberPressure()[1], 0.0);
}

TEST(VirtualRig, RateLimitAndSaturationBoundThePressure) {
  VirtualRigConfig c = quietConfig();
  c.rate_limit = 2.0;
  c.time_constant = {0.0};  // instantaneous valve: only the slew limit acts
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  rig.setCommand(Vec<2>(5.0, 1.0));  // 5 bar is clamped to p_max = 2
  for (int k = 0; k < 100; ++k) rig.advance();  // 0.1 s at 2 bar/s -> 0.2 bar
  EXPECT_NEAR(rig.chamberPressure()[0], 0.2, 1e-9);
  for (int k = 0; k < 2000; ++k) rig.advance();
  EXPECT_NEAR(rig.chamberPressure()[0], 2.0, 1e-12);
  EXPECT_NEAR(rig.chamberPressure()[1], 1.0, 1e-12);
}

TEST(VirtualRig, SettlesAtTheStaticEquilibriumOfTheModel) {
  VirtualRig2 rig(FingerModel2::thesis(), quietConfig());
  rig.reset(Vec<2>::Zero());
  const Vec<2> p(1.2, 0.7);
  rig.setCommand(p);
  for (int k = 0; k < 3000; ++k) rig.advance();
  // K q + G(q) = alpha p, evaluated with the model's inverse dynamics at rest.
  const FingerModel2 m = FingerModel2::thesis();
  FingerData2 d(m);
  const Vec<2> tau = inverseDynamics(m, d, rig.q(), Vec<2>::Zero().eval(), Vec<2>::Zero().eval());
  EXPECT_LT((tau - m.alpha.cwiseProduct(p)).norm(), 1e-9);
  // The filtered flex reading has settled on the angle too.
  EXPECT_NEAR(rig.measurement().q[0], rig.q()[0], 1e-9);
}

TEST(VirtualRig, FlexFilterIsFirstOrderAtTheCutoff) {
  // Step the *angle* seen by the sensor: reset at q0 then hold q0 -> the filter starts
  // settled; instead compare one filter step with the discrete first-order law.
  VirtualRigConfig c = quietConfig();
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>(0.5, 0.5));  // not an equilibrium: the finger moves
  const double y0 = rig.measurement().q[0];
  rig.advance();
  const double a = 1.0 - std::exp(-2.0 * M_PI * 30.0 / 1000.0);
  EXPECT_NEAR(rig.measurement().q[0], y0 + a * (rig.q()[0] - y0), 1e-12);
}

TEST(VirtualRig, QuantisedFlexReadingIsAMultipleOfTheStep) {
  VirtualRigConfig c;
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  rig.setCommand(Vec<2>(1.0, 1.0));
  for (int k = 0; k < 50; ++k) {
    rig.advance();
    for (int i = 0; i < 2; ++i) {
      const double r = rig.measurement().q[i] / c.flex_quantum;
      EXPECT_NEAR(r, std::round(r), 1e-9);
    }
  }
}

TEST(VirtualRig, ObstaclePushesBackWithThePenaltyLaw) {
  VirtualRigConfig c = quietConfig();
  c.obstacle.enabled = true;
  c.obstacle.point = Vec2(0.04, 0.0);
  c.obstacle.normal = Vec2(-1.0, 0.0);
  c.obstacle.stiffness = 100.0;
  c.obstacle.damping = 0.0;
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  rig.setCommand(Vec<2>(1.5, 1.5));
  for (int k = 0; k < 3000; ++k) rig.advance();
  const Vec2 tip = rig.tip();
  ASSERT_GT(tip.x(), 0.04);  // penetrates a little
  EXPECT_NEAR(rig.tipForce().x(), -100.0 * (tip.x() - 0.04), 1e-6);
  EXPECT_NEAR(rig.tipForce().y(), 0.0, 1e-12);
  // At rest the contact force balances: K q + G = alpha p + J^T f.
  const FingerModel2 m = FingerModel2::thesis();
  FingerData2 d(m);
  const Vec<2> tau = inverseDynamics(m, d, rig.q(), Vec<2>::Zero().eval(), Vec<2>::Zero().eval());
  computeKinematics(m, d, rig.q());
  const Vec<2> rhs = m.alpha.cwiseProduct(rig.chamberPressure()) + d.J_tip.transpose() * rig.tipForce();
  EXPECT_LT((tau - rhs).norm(), 1e-7);
}

TEST(VirtualRig, ForceWindowActsOnlyInsideItsWindow) {
  VirtualRigConfig c = quietConfig();
  c.force.enabled = true;
  c.force.start = 0.1;
  c.force.end = 0.2;
  c.force.force = Vec2(0.2, 0.0);
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  for (int k = 0; k < 300; ++k) {
    const double t = rig.time();
    rig.advance();
    const bool inside = t >= 0.1 - 1e-12 && t < 0.2 - 1e-3;
    if (inside) EXPECT_NEAR(rig.tipForce().x(), 0.2, 1e-12) << "t=" << t;
    if (t < 0.099 || t > 0.2005) EXPECT_EQ(rig.tipForce().x(), 0.0) << "t=" << t;
  }
}

TEST(VirtualRig, SampledForceProfileInterpolatesLinearly) {
  VirtualRigConfig c = quietConfig();
  c.force.enabled = true;
  c.force.times = {0.0, 1.0};
  c.force.forces = {Vec2(0.0, 0.0), Vec2(1.0, -2.0)};
  c.substeps = 1;
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  for (int k = 0; k < 500; ++k) rig.advance();
  // Last sub-step started at t = 0.499 s.
  EXPECT_NEAR(rig.tipForce().x(), 0.499, 1e-9);
  EXPECT_NEAR(rig.tipForce().y(), -0.998, 1e-9);
}

TEST(VirtualRig, FaultInjectionReplacesTheReading) {
  VirtualRig2 rig(FingerModel2::thesis(), quietConfig());
  rig.reset(Vec<2>::Zero());
  rig.overrideFlex(1, std::nan(""));
  rig.advance();
  EXPECT_TRUE(std::isnan(rig.measurement().q[1]));
  EXPECT_TRUE(std::isfinite(rig.measurement().q[0]));
  rig.clearOverrides();
  rig.advance();
  EXPECT_TRUE(std::isfinite(rig.measurement().q[1]));
}

TEST(VirtualRig, BadConfigIsRefusedNamingTheKey) {
  VirtualRigConfig c;
  c.p_max = -1.0;
  try {
    VirtualRig2 rig(FingerModel2::thesis(), c);
    FAIL() << "expected InvalidRigConfig";
  } catch (const InvalidRigConfig& e) {
    EXPECT_NE(std::string(e.what()).find("p_max"), std::string::npos);
  }
}

TEST(VirtualRig, DynamicSizeMatchesFixedSize) {
  VirtualRigConfig c;
  VirtualRig2 a(FingerModel2::thesis(), c);
  VirtualRig b(FingerModel::thesis(), c);
  a.reset(Vec<2>::Zero());
  b.reset(Eigen::VectorXd::Zero(2));
  a.setCommand(Vec<2>(1.0, 0.4));
  b.setCommand(Eigen::Vector2d(1.0, 0.4));
  for (int k = 0; k < 100; ++k) {
    a.advance();
    b.advance();
  }
  EXPECT_LT((a.q() - b.q()).norm(), 1e-12);
  EXPECT_LT((a.measurement().q - b.measurement().q).norm(), 1e-12);
}

TEST(VirtualRig, BaseComplianceTurnsTheFingerUnderTipLoad) {
  VirtualRigConfig c = quietConfig();
  c.force.enabled = true;
  c.force.start = 0.0;
  c.force.force = Vec2(0.2, 0.0);
  c.base_compliance = 0.5;  // rad / (N m)
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  for (int k = 0; k < 2000; ++k) rig.advance();
  const Vec2 tip = rig.tip();
  const double moment = tip.y() * 0.2;
  EXPECT_NEAR(rig.baseDeflection(), 0.5 * moment, 1e-6);
}

TEST(VirtualRig, AdvanceDoesNotAllocateForFixedOrDynamicSize) {
  VirtualRigConfig c;
  c.obstacle.enabled = true;
  c.force.enabled = true;
  c.force.start = 0.0;
  c.base_compliance = 0.1;
  c.flex_order = 3;       // the filter sections and the delay line are sized on construction
  c.flex_delay = 0.0042;
  VirtualRig2 a(FingerModel2::thesis(), c);
  VirtualRig b(FingerModel::thesis(), c);
  a.reset(Vec<2>::Zero());
  b.reset(Eigen::VectorXd::Zero(2));
  const Vec<2> cmd2(1.0, 1.0);
  const Eigen::VectorXd cmdN = Eigen::VectorXd::Constant(2, 1.0);
  EXPECT_EQ(test::heapAllocationsDuring([&] {
              for (int k = 0; k < 50; ++k) {
                a.setCommand(cmd2);
                a.advance();
                b.setCommand(cmdN);
                b.advance();
              }
            }),
            0);
}

namespace {
// Largest |q_rk4 - q_ros2| after 0.1 s of a sine protocol (3 s).
double ros2VersusRk4(VirtualRigConfig c, int ros2_substeps, long* allocs) {
  c.integrator = Method::Rk4;  // the reference: sub-stepped from the stiffness, 4th order
  VirtualRig2 rk(FingerModel2::thesis(), c);
  c.integrator = Method::Ros2;
  c.substeps = ros2_substeps;
  VirtualRig2 ro(FingerModel2::thesis(), c);
  rk.reset(Vec<2>::Zero());
  ro.reset(Vec<2>::Zero());
  double worst = 0.0;
  *allocs = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 1e-3;
    const Vec<2> cmd(0.9 + 0.6 * std::sin(3 * t), 0.9 + 0.6 * std::sin(3 * t + 1.57));
    rk.setCommand(cmd);
    rk.advance();
    *allocs += test::heapAllocationsDuring([&] {
      ro.setCommand(cmd);
      ro.advance();
    });
    if (t > 0.1) worst = std::max(worst, (rk.q() - ro.q()).cwiseAbs().maxCoeff());
  }
  return worst;
}
}  // namespace

TEST(VirtualRig, Ros2IntegratorAgreesWithRk4AndDoesNotAllocate) {
  long allocs = -1;
  const double free_motion = ros2VersusRk4(quietConfig(), 0, &allocs);
  EXPECT_EQ(allocs, 0);
  EXPECT_LT(free_motion, 1e-3);  // 2nd order at 1 ms: ~5e-4 rad, the filtered flex noise ~1e-3
  // Through contact on/off events (a 200 N/m wall dominates the stiffness) ROS2 needs finer
  // steps: the error falls with them (recorded in docs/virtual_rig.md).
  VirtualRigConfig c = quietConfig();
  c.obstacle.enabled = true;
  c.obstacle.point = Vec2(0.05, 0.0);
  const double contact1 = ros2VersusRk4(c, 1, &allocs);
  const double contact2 = ros2VersusRk4(c, 0, &allocs);  // the default: 2 steps per ms
  const double contact4 = ros2VersusRk4(c, 4, &allocs);
  std::printf("ROS2 vs RK4: free %.2e rad, contact 1 step/ms %.2e, 2 (default) %.2e, 4 %.2e\n",
              free_motion, contact1, contact2, contact4);
  EXPECT_EQ(allocs, 0);
  EXPECT_LT(contact2, 1e-3);  // below the filtered flex noise
  EXPECT_LT(contact4, contact1 / 4);
}

// The flex chain: the true angle delayed (linear interpolation, rest angle before the start)
// through flex_order exact first-order sections, written out here from the rig's true angles.
TEST(VirtualRig, FlexChainIsDelayThenFirstOrderSections) {
  VirtualRigConfig c = quietConfig();
  c.flex_order = 2;
  c.flex_cutoff = 15.0;
  c.flex_delay = 0.0027;
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>(0.1, 0.2));
  rig.setCommand(Vec<2>(1.2, 0.4));
  std::vector<double> q_true{rig.q()[0]}, read{rig.measurement().q[0]};
  for (int k = 0; k < 300; ++k) {
    rig.advance();
    q_true.push_back(rig.q()[0]);
    read.push_back(rig.measurement().q[0]);
  }
  const double a = 1.0 - std::exp(-2.0 * M_PI * 15.0 * 1e-3);
  double y1 = 0.1, y2 = 0.1;
  for (size_t k = 0; k < q_true.size(); ++k) {
    const double s = static_cast<double>(k) - 2.7;  // read position in samples
    const double seen = s <= 0.0 ? 0.1
                                 : q_true[static_cast<size_t>(std::floor(s))] * (1.0 - (s - std::floor(s))) +
                                       q_true[static_cast<size_t>(std::floor(s)) + 1] * (s - std::floor(s));
    y1 += a * (seen - y1);
    y2 += a * (y1 - y2);
    ASSERT_NEAR(read[k], y2, 1e-12) << "sample " << k;
  }
}

TEST(VirtualRig, BadFlexChainIsRefusedNamingTheKey) {
  VirtualRigConfig c;
  c.flex_order = 0;
  EXPECT_THROW(VirtualRig2(FingerModel2::thesis(), c), InvalidRigConfig);
  c.flex_order = 5;
  try {
    VirtualRig2 r(FingerModel2::thesis(), c);
    FAIL();
  } catch (const InvalidRigConfig& e) {
    EXPECT_NE(std::string(e.what()).find("flex_order"), std::string::npos);
  }
  c.flex_order = 1;
  c.flex_delay = 0.5;
  try {
    VirtualRig2 r(FingerModel2::thesis(), c);
    FAIL();
  } catch (const InvalidRigConfig& e) {
    EXPECT_NE(std::string(e.what()).find("flex_delay"), std::string::npos);
  }
}

// The flex sensor's backlash: at one pressure, approached from below and from above, the finger
// rests at one angle, and the readings differ by the scale times the backlash's width; the
// pressure reading of a vented chamber is its offset. The moves are slow and smooth (first three
// derivatives zero at both ends): a step makes the finger overshoot and turn back, and a
// backlash does not follow a small turn back.
TEST(VirtualRig, FlexBacklashSeparatesTheReadingsOfOneAngleApproachedFromBothSides) {
  VirtualRigConfig c = quietConfig();
  c.flex_cutoff = 0.0;
  c.flex_offset = {0.02, -0.01};
  c.flex_scale = {1.1, 0.9};
  c.flex_hysteresis = {0.04, 0.01};
  c.pressure_offset = {0.03, -0.02};
  VirtualRig2 rig(FingerModel2::thesis(), c);
  rig.reset(Vec<2>::Zero());
  EXPECT_NEAR(rig.measurement().p[0], 0.03, 1e-15);
  EXPECT_NEAR(rig.measurement().p[1], -0.02, 1e-15);
  double p_now = 0.0;
  auto moveTo = [&](double p, double seconds) {
    const int steps = static_cast<int>(seconds * 1000);
    for (int k = 1; k <= steps; ++k) {
      const double u = double(k) / steps, shape = u * u * u * u * (35 - 84 * u + 70 * u * u - 20 * u * u * u);
      rig.setCommand(Vec<2>::Constant(p_now + (p - p_now) * shape));
      rig.advance();
    }
    p_now = p;
    for (int k = 0; k < 3000; ++k) rig.advance();  // settle
  };
  moveTo(1.0, 8.0);
  const Vec<2> q_up = rig.q(), r_up = rig.measurement().q;
  moveTo(1.6, 8.0);
  moveTo(1.0, 8.0);
  const Vec<2> q_down = rig.q(), r_down = rig.measurement().q;
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(q_down[i], q_up[i], 1e-9) << "the same static equilibrium";
    EXPECT_NEAR(r_down[i] - r_up[i], c.flex_scale[i] * c.flex_hysteresis[i], 2e-5) << "segment " << i + 1;
    // from below the backlash lags by half its width: reading = offset + scale (q - h/2)
    EXPECT_NEAR(r_up[i], c.flex_offset[i] + c.flex_scale[i] * (q_up[i] - 0.5 * c.flex_hysteresis[i]), 2e-5);
  }
}
