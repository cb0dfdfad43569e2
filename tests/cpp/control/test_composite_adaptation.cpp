// The composite adaptation law (prediction error on the measured chamber pressure, least-squares
// gain) and the valve-lag lead of the adaptive-sliding controller, on the virtual rig (noise,
// 30 Hz flex chain, 30/50 ms valves) against the truth the rig simulates.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "softgrip/plant/virtual_rig.hpp"
#include "test_helpers.hpp"

using namespace softgrip;
using softgrip::test::scaledEstimate;

namespace {

struct Outcome {
  ThetaVec<2> ratio;  // theta_hat / theta_true at the end, [masses, K, D]
  Vec2 valve_lag;     // the lead's T_v at the end [s]
  double rmse;        // of the true angle over t >= 10 s [rad]
};

// The thesis finger, the adaptive-sliding free-motion reference (0.8 + 0.4 sin 2t), 15 s.
Outcome run(double scale, const std::function<void(AdaptiveSlidingGains&)>& change = {}) {
  VirtualRigConfig cfg;
  cfg.seed = 5;
  cfg.p_max = 3.0;
  VirtualRig2 rig(FingerModel2::thesis(), cfg);
  const FingerModel2 est = scaledEstimate(scale);
  AdaptiveSlidingGains g = adaptiveGainsPreset<2>("normalised", est);
  g.p_max = 3.0;
  if (change) change(g);
  AdaptiveSlidingController2 c(est, g);
  const SinusoidReference2 ref(Vec2::Constant(0.8), Vec2::Constant(0.4), Vec2::Constant(2.0), Vec2::Zero());
  const ClosedLoopLog log = simulateClosedLoop<2>(rig, c, ref, 15.0, Vec2(0.8, 0.8));
  double sq = 0.0;
  int k = 0;
  for (Eigen::Index i = 0; i < log.t.size(); ++i)
    if (log.t[i] >= 10.0) {
      sq += (log.q.row(i) - log.reference.row(i).head(2)).squaredNorm() / 2.0;
      ++k;
    }
  return {c.thetaHat().cwiseQuotient(dynamicParameters(FingerModel2::thesis())), c.valveLag(),
          std::sqrt(sq / k)};
}

}  // namespace

// Started 30 % low or high, the stiffness and damping are learnt to 3 % within 15 s and the
// valve lags (50 ms start for both chambers) to 3 %. Measured: K within 2.1 %, D within 2.7 %,
// T_v 29.7-30.5 and 48.6-49.9 ms, RMSE 2.9-3.1 mrad. The masses are not identifiable from this motion (their torque is a few percent of
// K q) and are not asserted.
TEST(CompositeAdaptation, LearnsStiffnessDampingAndValveLagsFromTheAppliedTorque) {
  for (double scale : {0.7, 1.3}) {
    const Outcome o = run(scale);
    for (int j = 2; j < 6; ++j) EXPECT_NEAR(o.ratio[j], 1.0, 0.03) << "scale " << scale << " theta " << j;
    EXPECT_NEAR(o.valve_lag[0], 0.03, 0.03 * 0.03) << scale;
    EXPECT_NEAR(o.valve_lag[1], 0.05, 0.03 * 0.05) << scale;
    EXPECT_LT(o.rmse, 0.005) << scale;
  }
}

// The mutants the law must beat. The gradient law alone (composite_weight 0) leaves the
// stiffness of a low start 20 % low (segment 1) and the damping 12-33 % high after 15 s (it
// absorbs what the lead leaves of the valve lag); without the lead the same estimates track 7x worse; and comparing the pressure
// with the angle without the flex chain's lag biases the damping by +11 % (the timing error of
// identification, in the loop).
TEST(CompositeAdaptation, GradientLawNoLeadAndNoSensorLagAreWorse) {
  const Outcome composite = run(0.7);
  const Outcome gradient = run(0.7, [](AdaptiveSlidingGains& g) { g.composite_weight = 0.0; });
  EXPECT_LT(gradient.ratio[2], 0.9);   // measured 0.80
  EXPECT_GT(gradient.ratio[5], 1.2);   // measured 1.33
  const Outcome no_lead = run(0.7, [](AdaptiveSlidingGains& g) {
    g.valve_lag = Eigen::VectorXd::Zero(1);
    g.estimate_valve_lag = false;
  });
  EXPECT_GT(no_lead.rmse, 4.0 * composite.rmse);
  const Outcome no_sensor_lag = run(0.7, [](AdaptiveSlidingGains& g) { g.sensor_lag = 0.0; });
  EXPECT_GT(no_sensor_lag.ratio[4], 1.06);  // measured 1.12 (with the lag: 0.994)
  EXPECT_GT(no_sensor_lag.ratio[5], 1.06);  // measured 1.12 (with the lag: 1.001)
}

// Periods without a pressure reading (has_p false) teach the composite law nothing: the run is
// bit-identical to the gradient law's.
TEST(CompositeAdaptation, PeriodsWithoutPressureAreSkipped) {
  const FingerModel2 est = scaledEstimate(0.7);
  AdaptiveSlidingGains g = adaptiveGainsPreset<2>("normalised", est);
  g.valve_lag = Eigen::VectorXd::Zero(1);
  g.estimate_valve_lag = false;
  AdaptiveSlidingController2 composite(est, g);
  g.composite_weight = 0.0;
  AdaptiveSlidingController2 gradient(est, g);
  MeasurementT<2> m = softgrip::test::measurement(0.0, Vec2(0.7, 0.7));
  m.p = Vec2(1.0, 1.2);
  m.has_p = false;
  composite.reset(m);
  gradient.reset(m);
  for (int k = 0; k < 500; ++k) {
    m.t = k * 1e-3;
    m.q = Vec2(0.7 + 0.2 * std::sin(0.01 * k), 0.7 + 0.1 * std::cos(0.01 * k));
    const ReferenceT<2> r{Vec2(0.8, 0.8), Vec2::Zero(), Vec2::Zero()};
    EXPECT_EQ(composite.step(1e-3, m, r), gradient.step(1e-3, m, r));
  }
  EXPECT_EQ(composite.thetaHat(), gradient.thetaHat());
  EXPECT_NE(composite.thetaHat(), dynamicParameters(est));  // the gradient law did move
}

TEST(CompositeAdaptation, RejectsBadSettings) {
  const FingerModel2 est = FingerModel2::thesis();
  auto make = [&](const std::function<void(AdaptiveSlidingGains&)>& change) {
    AdaptiveSlidingGains g = adaptiveGainsPreset<2>("normalised", est);
    change(g);
    AdaptiveSlidingController2 c(est, g);
  };
  EXPECT_THROW(make([](AdaptiveSlidingGains& g) { g.composite_weight = -1.0; }), std::invalid_argument);
  EXPECT_THROW(make([](AdaptiveSlidingGains& g) { g.forgetting = -0.1; }), std::invalid_argument);
  EXPECT_THROW(make([](AdaptiveSlidingGains& g) { g.sensor_lag = -1e-3; }), std::invalid_argument);
  EXPECT_THROW(make([](AdaptiveSlidingGains& g) { g.Ld = Eigen::VectorXd::Zero(1); }), std::invalid_argument);
  EXPECT_THROW(make([](AdaptiveSlidingGains& g) { g.valve_lag = Eigen::VectorXd::Zero(1); }),
               std::invalid_argument);  // estimate_valve_lag needs a start value
  EXPECT_THROW(make([](AdaptiveSlidingGains& g) { g.valve_lag = Eigen::VectorXd::Constant(3, 0.05); }),
               std::invalid_argument);  // wrong size
}

// Real-time: the composite law (its 6x6 Cholesky) and the lag estimate allocate nothing per
// step, fixed-size and dynamic.
TEST(CompositeAdaptation, StepDoesNotAllocate) {
  const FingerModel2 est = scaledEstimate(0.7);
  AdaptiveSlidingController2 c(est, adaptiveGainsPreset<2>("normalised", est));
  EXPECT_EQ(softgrip::test::allocationsInSteps<2>(c), 0);
  FingerModel estN = FingerModel::thesis();
  estN.mass *= 0.7;
  estN.stiffness *= 0.7;
  estN.damping *= 0.7;
  AdaptiveSlidingController cN(estN, adaptiveGainsPreset<Dynamic>("normalised", estN));
  EXPECT_EQ(softgrip::test::allocationsInSteps<Dynamic>(cN), 0);
}
