#include <gtest/gtest.h>

#include <cmath>

#include "softgrip/model/pcc_functions.hpp"

using softgrip::pccFunctions;

namespace {
// Closed forms in long double: an independent evaluation with ~3 more digits, accurate
// enough away from 0 to check the double series across the threshold.
struct Ref {
  long double sinc, cosc, comx, comy;
};
Ref closedForm(long double q) {
  return {std::sin(q) / q, (1 - std::cos(q)) / q, (q - std::sin(q)) / (q * q),
          (1 - std::cos(q)) / (q * q)};
}
}  // namespace

TEST(PccFunctions, ExactLimitsAtZero) {
  const auto f = pccFunctions(0.0);
  EXPECT_EQ(f.sinc.v, 1.0);
  EXPECT_EQ(f.cosc.v, 0.0);
  EXPECT_EQ(f.comx.v, 0.0);
  EXPECT_EQ(f.comy.v, 0.5);
  EXPECT_EQ(f.sinc.d1, 0.0);
  EXPECT_DOUBLE_EQ(f.cosc.d1, 0.5);
  EXPECT_DOUBLE_EQ(f.comx.d1, 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(f.sinc.d2, -1.0 / 3.0);
  EXPECT_DOUBLE_EQ(f.comy.d2, -1.0 / 12.0);
}

TEST(PccFunctions, SeriesMatchesClosedFormNearThreshold) {
  for (double q : {0.05, 0.1, 0.2, 0.2999, 0.3001, 0.5, -0.25}) {
    const auto f = pccFunctions(q);
    const Ref r = closedForm(q);
    EXPECT_NEAR(f.sinc.v, double(r.sinc), 1e-15) << q;
    EXPECT_NEAR(f.cosc.v, double(r.cosc), 1e-15) << q;
    EXPECT_NEAR(f.comx.v, double(r.comx), 1e-14) << q;
    EXPECT_NEAR(f.comy.v, double(r.comy), 1e-15) << q;
  }
}

TEST(PccFunctions, DerivativesMatchFiniteDifferences) {
  for (double q : {-2.0, -0.31, -0.1, 0.0, 1e-6, 0.15, 0.3, 0.7, 2.9}) {
    const double h = 1e-5;
    const auto f = pccFunctions(q), fp = pccFunctions(q + h), fm = pccFunctions(q - h);
    auto check = [&](const softgrip::Jet& j, const softgrip::Jet& jp, const softgrip::Jet& jm) {
      EXPECT_NEAR(j.d1, (jp.v - jm.v) / (2 * h), 1e-9) << q;
      EXPECT_NEAR(j.d2, (jp.d1 - jm.d1) / (2 * h), 1e-9) << q;
    };
    check(f.sinc, fp.sinc, fm.sinc);
    check(f.cosc, fp.cosc, fm.cosc);
    check(f.comx, fp.comx, fm.comx);
    check(f.comy, fp.comy, fm.comy);
  }
}

TEST(PccFunctions, ParityHoldsForNegativeAngles) {
  for (double q : {1e-9, 1e-4, 0.2, 0.4, 1.7}) {
    const auto a = pccFunctions(q), b = pccFunctions(-q);
    EXPECT_EQ(a.sinc.v, b.sinc.v);
    EXPECT_EQ(a.cosc.v, -b.cosc.v);
    EXPECT_EQ(a.comx.v, -b.comx.v);
    EXPECT_EQ(a.comy.v, b.comy.v);
  }
}

// The frame turn the kinematics chain with (sin q, cos q from the same evaluation): against
// long-double sin and cos, on both sides of the series threshold and at 0.
TEST(PccFunctions, FrameTurnIsSinAndCosToRounding) {
  for (double q : {0.0, 1e-9, -1e-4, 0.1, -0.2999, 0.3, 0.3001, 1.0, -2.5, 3.1}) {
    const auto f = pccFunctions(q);
    const long double ql = q;
    EXPECT_NEAR(f.sin_q, double(std::sin(ql)), 2.3e-16) << q;  // 1 ulp of a value <= 1
    EXPECT_NEAR(f.cos_q, double(std::cos(ql)), 2.3e-16) << q;
  }
  EXPECT_EQ(pccFunctions(0.0).sin_q, 0.0);
  EXPECT_EQ(pccFunctions(0.0).cos_q, 1.0);
}
