#include <gtest/gtest.h>

#include <cmath>

#include "softgrip/control/reference.hpp"

using namespace softgrip;

namespace {
// Central differences of q and dq against the generator's analytic dq and ddq.
template <int N>
void expectDerivativesMatchFiniteDifferences(const ReferenceGeneratorT<N>& g, double t0,
                                             double t1, double tol) {
  const double h = 1e-6;
  for (double t = t0; t <= t1; t += (t1 - t0) / 97.0) {
    const auto r = g.at(t), rp = g.at(t + h), rm = g.at(t - h);
    for (int i = 0; i < g.n(); ++i) {
      EXPECT_NEAR(r.dq[i], (rp.q[i] - rm.q[i]) / (2 * h), tol) << "t = " << t;
      EXPECT_NEAR(r.ddq[i], (rp.dq[i] - rm.dq[i]) / (2 * h), tol) << "t = " << t;
    }
  }
}
}  // namespace

TEST(SinusoidReference, ThesisAdaptiveProtocolValues) {
  SinusoidReference2 g(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2(0.0, 0.0));
  const auto r = g.at(0.25);
  EXPECT_DOUBLE_EQ(r.q[0], 0.8 + 0.4 * std::sin(0.5));
  EXPECT_DOUBLE_EQ(r.dq[1], 0.8 * std::cos(0.5));
}

TEST(SinusoidReference, DerivativesMatchFiniteDifferences) {
  SinusoidReference2 g(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(3.0, 3.0), Vec2(0.0, 1.57));
  expectDerivativesMatchFiniteDifferences(g, 0.0, 5.0, 1e-6);
}

TEST(SmoothStepReference, StartsAndEndsAtRestAndIsC2) {
  SmoothStepReference2 g(Vec2(0.2, 0.1), Vec2(1.0, 0.5), 1.0, 0.5);
  const auto r0 = g.at(0.5), r1 = g.at(2.0), mid = g.at(1.25);
  EXPECT_DOUBLE_EQ(r0.q[0], 0.2);
  EXPECT_DOUBLE_EQ(r1.q[1], 0.5);
  EXPECT_EQ(r0.dq[0], 0.0);
  EXPECT_EQ(r1.ddq[1], 0.0);
  EXPECT_NEAR(mid.q[0], 0.6, 1e-12);  // symmetric quintic passes the midpoint at half time
  expectDerivativesMatchFiniteDifferences(g, 0.9, 1.6, 1e-5);
}

TEST(SplineReference, InterpolatesItsSamplesAndIsC2AtTheKnots) {
  Eigen::VectorXd t(6);
  t << 0.0, 0.3, 1.0, 1.2, 2.0, 3.0;
  Eigen::MatrixXd q(6, 2);
  for (int k = 0; k < 6; ++k) q.row(k) << std::sin(t[k]), 0.5 * t[k] * t[k];
  SplineReference2 g(t, q);
  for (int k = 1; k < 5; ++k) {
    const double e = 1e-9;
    const auto a = g.at(t[k] - e), b = g.at(t[k] + e), c = g.at(t[k]);
    EXPECT_NEAR(c.q[0], q(k, 0), 1e-12);
    EXPECT_NEAR(c.q[1], q(k, 1), 1e-12);
    EXPECT_NEAR(a.dq[0], b.dq[0], 1e-7);
    EXPECT_NEAR(a.ddq[1], b.ddq[1], 1e-6);
  }
  expectDerivativesMatchFiniteDifferences(g, 0.05, 2.95, 1e-4);
}

TEST(SplineReference, ReproducesAStraightLineExactly) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(5, 0.0, 4.0);
  Eigen::MatrixXd q(5, 2);
  q.col(0) = 0.1 + 0.2 * t.array();
  q.col(1) = -0.3 * t;
  SplineReference2 g(t, q);
  const auto r = g.at(2.7);
  EXPECT_NEAR(r.q[0], 0.1 + 0.2 * 2.7, 1e-12);
  EXPECT_NEAR(r.dq[1], -0.3, 1e-12);
  EXPECT_NEAR(r.ddq[0], 0.0, 1e-12);
}

TEST(SplineReference, HoldsTheEndValuesOutsideItsRange) {
  Eigen::VectorXd t(3);
  t << 1.0, 2.0, 3.0;
  Eigen::MatrixXd q(3, 2);
  q << 0.1, 0.2, 0.5, 0.6, 0.9, 1.0;
  SplineReference2 g(t, q);
  EXPECT_DOUBLE_EQ(g.at(0.0).q[0], 0.1);
  EXPECT_DOUBLE_EQ(g.at(5.0).q[1], 1.0);
  EXPECT_EQ(g.at(5.0).dq[0], 0.0);
}

TEST(SplineReference, RefusesNonIncreasingTimesNamingTheSample) {
  Eigen::VectorXd t(3);
  t << 0.0, 1.0, 1.0;
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(3, 2);
  try {
    SplineReference2 g(t, q);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 2"), std::string::npos) << e.what();
  }
}
