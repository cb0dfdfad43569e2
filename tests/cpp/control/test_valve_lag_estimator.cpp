// The online valve-lag estimate against a first-order valve simulated here (exact step of
// T p' = u - p), with the rig's pressure noise, and against the plain least-squares slope the
// estimator must not be (it is biased by the noise that enters both of its sides).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "softgrip/control/valve_lag_estimator.hpp"

using namespace softgrip;

namespace {

struct ValveRun {
  double lag_hat;   // the estimator's T_v at the end [s]
  double plain_ls;  // least squares of dp on (u - p_meas) over the same samples, as T_v [s]
};

// Chamber of lag T [s] and slew limit [bar/s] (the virtual rig's valve), driven for `seconds`
// at 1 kHz by a smooth command around 1 bar plus small steps, read with `noise` [bar] std.
ValveRun runValve(double T, double lag0, double noise, double slew, double seconds, unsigned seed) {
  const double dt = 1e-3;
  ValveLagEstimatorT<1> est(Vec<1>::Constant(lag0), 0.05, 0.05, slew);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  double p = 1.0, p_meas = p + n(rng), sxx = 0.0, sxy = 0.0;
  est.start(Vec<1>::Constant(p_meas));
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    const double t = k * dt;
    // a 2 rad/s sinusoid like the thesis reference, led like the controller does, plus a
    // 10 mbar square wave (the feedback's share)
    const double u = 1.0 + 0.4 * std::sin(2.0 * t) + T * 0.8 * std::cos(2.0 * t) +
                     0.01 * ((k / 50) % 2 == 0 ? 1.0 : -1.0);
    const double dp = std::clamp((1.0 - std::exp(-dt / T)) * (u - p), -slew * dt, slew * dt);
    p += dp;
    const double p_next = p + n(rng);
    est.update(dt, Vec<1>::Constant(u), Vec<1>::Constant(p_meas), Vec<1>::Constant(p_next));
    sxx += (u - p_meas) * (u - p_meas);
    sxy += (u - p_meas) * (p_next - p_meas);
    p_meas = p_next;
  }
  return {est.lag()[0], -dt / std::log1p(-sxy / sxx)};
}

}  // namespace

// 5 mbar of noise (the virtual rig's), lags 20-80 ms (the campaign's range), starting 30 % off
// either way: within 3 % after 20 s. The plain slope on the same data is > 20 % short.
TEST(ValveLagEstimator, InstrumentalVariablesRemoveTheNoiseBias) {
  unsigned seed = 1;
  for (double T : {0.02, 0.05, 0.08}) {
    for (double start : {0.7, 1.3}) {
      const ValveRun r = runValve(T, start * T, 0.005, 1e9, 20.0, seed++);
      EXPECT_NEAR(r.lag_hat, T, 0.03 * T) << "T " << T << " start " << start;
      EXPECT_LT(r.plain_ls, 0.8 * T) << "T " << T;  // why plain least squares is not used
    }
  }
}

// Without noise the estimate is the valve's lag but for the prior's share (the forgetting leaks
// towards it: measured 0.3 % after 10 s from a 50 % high start). A discretisation slip
// (a = dt / T instead of 1 - exp(-dt / T)) would be off by dt / (2 T) = 1.25 %.
TEST(ValveLagEstimator, NoiseFreeEstimateIsTheValvesLag) {
  const ValveRun r = runValve(0.04, 0.06, 0.0, 1e9, 10.0, 3);
  EXPECT_NEAR(r.lag_hat, 0.04, 0.005 * 0.04);
}

// A valve at its slew limit follows the slew, not the lag: those samples are left out, so
// an aggressive command does not inflate the estimate (a 20 bar/s valve here binds whenever
// |u - p| > 0.4 bar at 20 ms).
TEST(ValveLagEstimator, SlewLimitedSamplesAreLeftOut) {
  const double dt = 1e-3, T = 0.02, slew = 20.0;
  ValveLagEstimatorT<1> est(Vec<1>::Constant(0.03), 0.05, 0.05, slew);
  double p = 0.0;
  est.start(Vec<1>::Constant(p));
  for (int k = 0; k < 20000; ++k) {
    const double u = (k / 400) % 2 == 0 ? 2.5 : 0.5 + 0.3 * std::sin(0.01 * k);  // 2 bar steps
    const double dp = std::clamp((1.0 - std::exp(-dt / T)) * (u - p), -slew * dt, slew * dt);
    const double p_next = p + dp;
    est.update(dt, Vec<1>::Constant(u), Vec<1>::Constant(p), Vec<1>::Constant(p_next));
    p = p_next;
  }
  EXPECT_NEAR(est.lag()[0], T, 0.03 * T);
}

TEST(ValveLagEstimator, RejectsBadSettings) {
  EXPECT_THROW(ValveLagEstimatorT<1>(Vec<1>::Constant(0.0), 0.05, 0.05, 20.0), std::invalid_argument);
  EXPECT_THROW(ValveLagEstimatorT<1>(Vec<1>::Constant(0.05), 0.0, 0.05, 20.0), std::invalid_argument);
  EXPECT_THROW(ValveLagEstimatorT<1>(Vec<1>::Constant(0.05), 0.05, -1.0, 20.0), std::invalid_argument);
  EXPECT_THROW(ValveLagEstimatorT<1>(Vec<1>::Constant(0.05), 0.05, 0.05, 0.0), std::invalid_argument);
}
