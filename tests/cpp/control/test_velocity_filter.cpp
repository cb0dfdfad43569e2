#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "softgrip/control/velocity_filter.hpp"

using namespace softgrip;

TEST(VelocityFilter, RateOfARampConvergesToItsSlope) {
  VelocityFilterT<2> f(2, 20.0);
  f.reset(Vec2::Zero());
  const double dt = 1e-3;
  Vec2 v;
  for (int k = 1; k <= 1000; ++k) v = f.update(dt, Vec2(0.5 * k * dt, -2.0 * k * dt));
  EXPECT_NEAR(v[0], 0.5, 1e-9);
  EXPECT_NEAR(v[1], -2.0, 1e-9);
}

// Continuous filter: V(jw)/Q(jw) = jw wc^2 / (wc + jw)^2. At w << wc the rate of a sinusoid
// has gain ~ w and lags the true derivative by ~2 w / wc rad.
TEST(VelocityFilter, SlowSinusoidRateMatchesTheFilterTransferFunction) {
  const double fc = 20.0, wc = 2 * M_PI * fc, w = 3.0, dt = 1e-3;
  VelocityFilterT<Dynamic> f(1, fc);
  Eigen::VectorXd q(1);
  q[0] = 0.0;
  f.reset(q);
  double max_err = 0.0;
  const std::complex<double> jw(0.0, w);
  const std::complex<double> H = jw * wc * wc / ((wc + jw) * (wc + jw));
  for (int k = 1; k <= 5000; ++k) {
    const double t = k * dt;
    q[0] = std::sin(w * t);
    const double v = f.update(dt, q)[0];
    if (t > 2.0) {
      const double expected = std::abs(H) * std::sin(w * t + std::arg(H));
      max_err = std::max(max_err, std::abs(v - expected));
    }
  }
  EXPECT_LT(max_err, 1e-3);  // the first-order-hold discretisation is near exact here
}

TEST(VelocityFilter, SettlesWithoutRingingWhenDtIsLongerThanItsTimeConstant) {
  VelocityFilterT<2> f(2, 200.0);
  f.reset(Vec2::Zero());
  f.update(0.1, Vec2(1.0, 1.0));  // one long gap (w dt = 126)
  const Vec2 v = f.update(0.1, Vec2(1.0, 1.0));
  EXPECT_NEAR(f.filtered()[0], 1.0, 1e-9);
  EXPECT_NEAR(v[1], 0.0, 1e-9);
}
