// The core layer's shared rules, each against an independent statement of it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "softgrip/core/lowpass.hpp"
#include "softgrip/core/pressure_limits.hpp"

using namespace softgrip;

TEST(ClampPressure, IsTheNearestPointOfZeroToPmaxAndVentsNonFinite) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-5, 5), top(0.1, 3);
  for (int k = 0; k < 10000; ++k) {
    const double p = u(rng), p_max = top(rng);
    const double c = clampPressure(p, p_max);
    // the nearest point of the interval: |c - p| is the distance of p to [0, p_max]
    const double distance = p < 0 ? -p : (p > p_max ? p - p_max : 0.0);
    ASSERT_GE(c, 0.0);
    ASSERT_LE(c, p_max);
    ASSERT_DOUBLE_EQ(std::abs(c - p), distance) << p << " in [0, " << p_max << "]";
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(clampPressure(std::nan(""), 2.0), 0.0);
  EXPECT_EQ(clampPressure(inf, 2.0), 0.0);  // not saturated to p_max: +inf is no command
  EXPECT_EQ(clampPressure(-inf, 2.0), 0.0);
  const Vec2 v = clampPressure<2>(Vec2(3.0, -1.0), Vec2(1.5, 2.0));
  EXPECT_EQ(v, Vec2(1.5, 0.0));
  EXPECT_EQ(clampPressure<2>(Vec2(0.7, 9.0), 2.0), Vec2(0.7, 2.0));
}

TEST(LowPassCoefficient, IsTheStepInvariantFirstOrderLagAndKeepsPrecisionAtHighRates) {
  // The continuous lag y' = w (x - y) over a held step of dt moves y by (1 - e^{-w dt}) (x - y).
  for (double fc : {1.0, 10.0, 30.0, 200.0})
    for (double dt : {1e-4, 1e-3, 1e-2}) {
      const double w = 2 * M_PI * fc;
      EXPECT_NEAR(lowPassCoefficient(fc, dt), 1.0 - std::exp(-w * dt), 1e-15);
    }
  // w dt = 1e-9: the series w dt - (w dt)^2 / 2 is exact to 1e-27; 1 - exp() loses ~1e-7 of it.
  const double fc = 1e-9 / (2 * M_PI), x = 1e-9;
  EXPECT_NEAR(lowPassCoefficient(fc, 1.0) / (x - x * x / 2), 1.0, 1e-15);
  EXPECT_EQ(lowPassCoefficient(0.0, 1e-3), 1.0);  // no filter: y_k = x_k
  EXPECT_EQ(lowPassStep(0.25, 1.25, 0.5), 0.75);
}
