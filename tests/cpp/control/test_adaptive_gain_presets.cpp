// The adaptive-sliding gain presets and the robust modifications of the adaptation law
// (dead zone, sigma-modification), against values and laws computed here by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"

using namespace softgrip;
using softgrip::test::measurement;
using softgrip::test::reference;
using softgrip::test::scaledEstimate;

// Table 4.1 as printed: Kv 0.002, Kp 0.015, Ld 0.001, Lambda 10; no robust modification.
TEST(AdaptiveGainPresets, ThesisIsTable41) {
  const AdaptiveSlidingGains g = adaptiveGainsPreset<2>("thesis", FingerModel2::thesis());
  ASSERT_EQ(g.Ld.size(), 1);
  EXPECT_EQ(g.Ld[0], 0.001);
  EXPECT_EQ(g.Kv[0], 0.002);
  EXPECT_EQ(g.Kp[0], 0.015);
  EXPECT_EQ(g.Lambda[0], 10.0);
  EXPECT_EQ(g.s_dead_zone.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(g.leakage, 0.0);
  EXPECT_EQ(g.composite_weight, 0.0);  // the gradient law 4-9 alone
  EXPECT_EQ(g.valve_lag.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_FALSE(g.estimate_valve_lag);
}

// Ld_j = gamma u_j^2 with u_j = 0.3 |theta_j| (no standard errors), and for the damping
// u_D,i = 0.3 D_i + K_i * 0.05 s (the valve-lag term): thesis finger values (Table 3.2) typed
// in, not read back from the model. The box is theta(0) + 10 u.
TEST(AdaptiveGainPresets, NormalisedScalesEachParameterByItsSquaredUncertainty) {
  const AdaptationScaling s;
  const AdaptiveSlidingGains g = adaptiveGainsPreset<2>("normalised", FingerModel2::thesis());
  const double theta[6] = {0.020, 0.0251, 0.068, 0.070, 0.0029, 0.0029};
  const double u[6] = {0.3 * 0.020, 0.3 * 0.0251, 0.3 * 0.068, 0.3 * 0.070,
                       0.3 * 0.0029 + 0.068 * 0.05, 0.3 * 0.0029 + 0.070 * 0.05};
  ASSERT_EQ(g.Ld.size(), 6);
  ASSERT_EQ(g.theta_max.size(), 6);
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(g.Ld[j], s.gamma * u[j] * u[j], 1e-12 * g.Ld[j]) << j;
    EXPECT_NEAR(g.theta_max[j], theta[j] + 10 * u[j], 1e-15) << j;
  }
  // masses and stiffness: the relative rate Ld_j / theta_j^2 is the same for each
  for (int j = 1; j < 4; ++j)
    EXPECT_NEAR(g.Ld[j] / (theta[j] * theta[j]), g.Ld[0] / (theta[0] * theta[0]), 1e-9);
  EXPECT_GT(g.s_dead_zone[0], 0.0);
  EXPECT_EQ(g.leakage, 0.0);  // the composite law's forgetting bounds the estimate instead
  EXPECT_GT(g.force_leakage, 0.0);
  EXPECT_EQ(g.composite_weight, s.composite_weight);
  EXPECT_GT(g.composite_weight, 0.0);
  EXPECT_TRUE(g.estimate_valve_lag);
  EXPECT_EQ(g.valve_lag[0], 0.05);
}

// With standard errors: u_j = max(3 sigma_j, 0.1 |theta_j|); NaN (the masses of an
// identification) falls back to 0.3 |theta_j|.
TEST(AdaptiveGainPresets, StandardErrorsSetTheUncertaintyWithAFloor) {
  Eigen::VectorXd se(6);
  se << NAN, NAN, 0.004, 0.0001, 0.0003, 0.0;
  const Eigen::VectorXd u = adaptationUncertainty<2>(FingerModel2::thesis(), se);
  EXPECT_NEAR(u[0], 0.3 * 0.020, 1e-15);
  EXPECT_NEAR(u[1], 0.3 * 0.0251, 1e-15);
  EXPECT_NEAR(u[2], 3 * 0.004, 1e-15);      // 3 sigma = 0.012 > 0.1 K = 0.0068
  EXPECT_NEAR(u[3], 0.1 * 0.070, 1e-15);    // 3 sigma = 0.0003 < floor 0.007
  EXPECT_NEAR(u[4], 3 * 0.0003 + 0.068 * 0.05, 1e-15);    // 0.0009 > 0.00029, plus the lag term
  EXPECT_NEAR(u[5], 0.3 * 0.0029 + 0.070 * 0.05, 1e-15);  // a zero standard error means "unknown"
}

TEST(AdaptiveGainPresets, BadNamesAndSizesAreRefusedByName) {
  try {
    adaptiveGainsPreset<2>("fast", FingerModel2::thesis());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast': unknown; expected one of thesis, normalised"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(adaptationUncertainty<2>(FingerModel2::thesis(), Eigen::VectorXd::Ones(4)),
               std::invalid_argument);
  AdaptiveSlidingGains g;
  g.leakage = -1.0;
  EXPECT_THROW(AdaptiveSlidingController2(FingerModel2::thesis(), g), std::invalid_argument);
  g.leakage = 0.0;
  g.s_dead_zone = Eigen::VectorXd::Constant(3, 0.01);
  EXPECT_THROW(AdaptiveSlidingController2(FingerModel2::thesis(), g), std::invalid_argument);
}

// One step of the law with the dead zone: theta_hat(1) - theta_hat(0) = -dt Ld Y^T s_dz with
// s_dz = sign(s) max(|s| - delta, 0), Y from the model layer at the same arguments.
TEST(AdaptiveGainPresets, DeadZoneShrinksTheSlidingVariableTheLawSees) {
  const FingerModel2 est = scaledEstimate(0.7);
  AdaptiveSlidingGains g;
  g.Ld = Eigen::VectorXd::Constant(1, 0.01);
  g.estimate_force = false;
  g.p_max = 50.0;  // nothing clips
  g.s_dead_zone = Eigen::VectorXd::Constant(1, 0.3);
  AdaptiveSlidingController2 c(est, g);
  const Vec2 q(0.5, 0.6), dq(0.1, -0.2), qd(0.52, 0.53);
  const ReferenceT<2> r = reference(qd);
  c.reset(measurement(0.0, q, &dq));
  const ThetaVec<2> before = c.thetaHat();
  c.step(1e-3, measurement(0.0, q, &dq), r);
  const Vec2 s = dq + 10.0 * (q - qd);  // Lambda = 10: s = (-0.1, 0.5)
  const Vec2 dqr = -10.0 * (q - qd), ddqr = -10.0 * dq;
  FingerData2 d(est);
  const RegressorMat<2> Y = dynamicRegressor(est, d, q, dq, dqr, ddqr);
  Vec2 sdz;
  for (int i = 0; i < 2; ++i) sdz[i] = std::copysign(std::max(std::abs(s[i]) - 0.3, 0.0), s[i]);
  const ThetaVec<2> expected = before - 1e-3 * 0.01 * (Y.transpose() * sdz);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(c.thetaHat()[j], expected[j], 1e-15) << j;
  EXPECT_EQ(sdz[0], 0.0);   // |s_1| = 0.1 inside the zone: segment 1's error moves nothing
  EXPECT_NE(sdz[1], 0.0);   // |s_2| = 0.5
}

// Sigma-modification alone (the law sees s = 0 inside a wide dead zone): theta_hat - theta0
// decays as (1 - leakage dt)^k, the exact solution of the discretised leak.
TEST(AdaptiveGainPresets, LeakagePullsTheEstimateBackToItsStartAtItsRate) {
  AdaptiveSlidingGains g;
  g.Ld = Eigen::VectorXd::Constant(1, 0.05);
  g.estimate_force = false;
  g.p_max = 50.0;
  g.leakage = 0.5;
  AdaptiveSlidingController2 c(scaledEstimate(0.7), g);
  const Vec2 q(0.3, 0.3), dq = Vec2::Zero();
  c.reset(measurement(0.0, q, &dq));
  const ThetaVec<2> theta0 = c.thetaHat();
  for (int k = 0; k < 200; ++k) c.step(1e-3, measurement(k * 1e-3, q, &dq), reference(Vec2(0.8, 0.8)));
  const ThetaVec<2> moved = c.thetaHat() - theta0;
  ASSERT_GT(moved.cwiseAbs().maxCoeff(), 1e-5);
  // now on the reference: s = 0, only the leak acts
  for (int k = 0; k < 1000; ++k) c.step(1e-3, measurement(0.2 + k * 1e-3, Vec2(0.8, 0.8), &dq),
                                        reference(Vec2(0.8, 0.8)));
  const double decay = std::pow(1.0 - 0.5 * 1e-3, 1000);
  for (int j = 0; j < 6; ++j)
    if (std::abs(moved[j]) > 1e-12)
      EXPECT_NEAR((c.thetaHat() - theta0)[j], decay * moved[j], 1e-9 * std::abs(moved[j]) + 1e-15) << j;
}

TEST(AdaptiveGainPresets, NormalisedStepDoesNotAllocate) {
  // the normalised preset's dead zone and leakage branches included (every step branch)
  const FingerModel2 est = scaledEstimate(0.7);
  AdaptiveSlidingController2 c(est, adaptiveGainsPreset<2>("normalised", est));
  EXPECT_EQ(softgrip::test::allocationsInSteps<2>(c), 0);
}
