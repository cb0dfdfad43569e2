// Gripper references: the thesis protocol's printed values, and derivatives that agree with
// central differences of the positions (an independent computation of dx and ddx).
#include <gtest/gtest.h>

#include <cmath>

#include "softgrip/control/grasp_reference.hpp"

using namespace softgrip;

TEST(GraspReference, ThesisProtocolAsPrinted) {
  const auto ref = thesisGraspReference();
  const double t_peak = M_PI / 6.0;  // sin(3t) = 1
  const GripperReference r0 = ref->at(0.0), r1 = ref->at(t_peak);
  EXPECT_NEAR(r0.xL.x(), 0.010, 1e-15);
  EXPECT_NEAR(r0.xL.y(), 0.081, 1e-15);
  EXPECT_NEAR(r1.xL.x(), 0.020, 1e-12);  // 10 + 10 mm
  EXPECT_NEAR(r1.xL.y(), 0.064, 1e-12);  // 81 - 17 mm
  for (const auto& r : {r0, r1}) {
    EXPECT_EQ(r.xE, Vec2(0.020, 0.0));
    EXPECT_EQ(r.dxE, Vec2::Zero());
    EXPECT_EQ(r.ddxE, Vec2::Zero());
  }
  EXPECT_NEAR(r0.dxL.x(), 0.030, 1e-12);   // 10 mm * 3 rad/s
  EXPECT_NEAR(r0.dxL.y(), -0.051, 1e-12);  // -17 mm * 3 rad/s
}

TEST(GraspReference, DerivativesMatchCentralDifferences) {
  const auto ref = sinusoidGraspReference(Vec2(0.01, 0.08), Vec2(0.004, -0.007), Vec2(2.0, 5.0),
                                          Vec2(0.3, -1.1), Vec2(0.02, 0.001));
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 1.9, 4.2}) {
    const GripperReference a = ref->at(t - h), b = ref->at(t + h), r = ref->at(t);
    EXPECT_LT(((b.xL - a.xL) / (2 * h) - r.dxL).norm(), 1e-9) << "t = " << t;
    EXPECT_LT(((b.dxL - a.dxL) / (2 * h) - r.ddxL).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((b.xE - a.xE) / (2 * h) - r.dxE).norm(), 1e-12) << "t = " << t;
  }
}

TEST(GraspReference, RefusesAMissingCurve) {
  auto two = std::make_shared<SinusoidReferenceT<2>>(Vec2::Zero(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  EXPECT_THROW(GraspCurveReference(nullptr, two), std::invalid_argument);
  EXPECT_THROW(GraspCurveReference(two, nullptr), std::invalid_argument);
}
