#include <gtest/gtest.h>

#include "test_helpers.hpp"

using namespace softgrip;

namespace {

// Integrate the centre line independently of the chained closed form: the tangent at arc
// length s of segment i points at angle phi_i + q_i s / L_i (from +y towards +x), so
// p = int (sin angle, cos angle) ds, here by composite Simpson with many panels.
Vec2 integratedTip(const FingerModel& model, const Eigen::VectorXd& q) {
  Vec2 p = Vec2::Zero();
  double phi = 0.0;
  for (int i = 0; i < model.n(); ++i) {
    const int panels = 2000;
    const double L = model.length[i], h = L / panels;
    auto tangent = [&](double s) {
      const double a = phi + q[i] * s / L;
      return Vec2(std::sin(a), std::cos(a));
    };
    Vec2 acc = tangent(0) + tangent(L);
    for (int k = 1; k < panels; ++k) acc += (k % 2 ? 4.0 : 2.0) * tangent(k * h);
    p += acc * h / 3.0;
    phi += q[i];
  }
  return p;
}

template <class F>
Eigen::MatrixXd finiteDifference(F f, const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    J.col(j) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

}  // namespace

TEST(Kinematics, ChainedTipEqualsIntegratedCentreLine) {
  std::mt19937 rng(1);
  const auto model = test::randomModel(rng, 2);
  FingerData data(model);
  for (double a : test::specialAngles())
    for (double b : test::specialAngles()) {
      Eigen::VectorXd q(2);
      q << a, b;
      computeKinematics(model, data, q);
      ASSERT_TRUE(data.tip.allFinite());
      EXPECT_NEAR((data.tip - integratedTip(model, q)).norm(), 0.0, 1e-12) << a << ", " << b;
    }
}

TEST(Kinematics, StraightFingerPointsAlongY) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  computeKinematics(model, data, Eigen::VectorXd::Zero(2).eval());
  EXPECT_EQ(data.tip.x(), 0.0);
  EXPECT_DOUBLE_EQ(data.tip.y(), 0.067 + 0.077);
  EXPECT_DOUBLE_EQ(data.com(1, 0), 0.067 / 2);
}

TEST(Kinematics, PositiveBendMovesTipTowardsPlusX) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  Eigen::VectorXd q(2);
  q << 0.5, 0.5;
  computeKinematics(model, data, q);
  EXPECT_GT(data.tip.x(), 0.0);
  q << -0.5, -0.5;
  computeKinematics(model, data, q);
  EXPECT_LT(data.tip.x(), 0.0);
}

TEST(Kinematics, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(2);
  for (int n : {1, 2, 4}) {
    const auto model = test::randomModel(rng, n);
    FingerData data(model);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = trial < 2 ? 0.0 : (trial < 4 ? 1e-7 * u(rng) : u(rng));
      computeKinematics(model, data, q);
      const Eigen::MatrixXd J = data.J_tip, Jc = data.J_com;
      auto tipOf = [&](const Eigen::VectorXd& x) {
        FingerData d(model);
        computeKinematics(model, d, x);
        return Eigen::VectorXd(d.tip);
      };
      auto comOf = [&](const Eigen::VectorXd& x) {
        FingerData d(model);
        computeKinematics(model, d, x);
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(d.com.data(), 2 * n));
      };
      EXPECT_LT((J - finiteDifference(tipOf, q)).norm(), 1e-8) << "n=" << n;
      EXPECT_LT((Jc - finiteDifference(comOf, q)).norm(), 1e-8) << "n=" << n;
    }
  }
}

TEST(Kinematics, JacobianRatesMatchFiniteDifferencesAlongMotion) {
  std::mt19937 rng(3);
  for (int n : {1, 2, 4}) {
    const auto model = test::randomModel(rng, n);
    FingerData data(model), dp(model), dm(model);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(n), dq(n);
      for (int i = 0; i < n; ++i) {
        q[i] = trial < 3 ? 1e-9 * trial : u(rng);
        dq[i] = u(rng);
      }
      computeKinematics(model, data, q);
      computeKinematicsDerivatives(model, data, dq);
      const double h = 1e-6;
      computeKinematics(model, dp, (q + h * dq).eval());
      computeKinematics(model, dm, (q - h * dq).eval());
      const Eigen::MatrixXd fdTip = (dp.J_tip - dm.J_tip) / (2 * h);
      const Eigen::MatrixXd fdCom = (dp.J_com - dm.J_com) / (2 * h);
      EXPECT_LT((data.dJ_tip - fdTip).norm(), 1e-7) << "n=" << n;
      EXPECT_LT((data.dJ_com - fdCom).norm(), 1e-7) << "n=" << n;
    }
  }
}

TEST(Kinematics, TipIsLinearInLengthsThroughKinematicRegressor) {
  std::mt19937 rng(4);
  const auto model = test::randomModel(rng, 3);
  FingerData data(model);
  for (double a : test::specialAngles()) {
    Eigen::VectorXd q(3);
    q << a, -0.7 * a, 1.3;
    computeKinematics(model, data, q);
    const Vec2 viaRegressor = kinematicRegressor<Dynamic>(q) * model.length;
    EXPECT_LT((viaRegressor - data.tip).norm(), 1e-15);
  }
}

TEST(Kinematics, FixedAndDynamicSizesAgree) {
  const auto m = FingerModel::thesis();
  const auto m2 = m.cast<2>();
  FingerData d(m);
  FingerData2 d2(m2);
  Eigen::VectorXd q(2), dq(2);
  q << 0.4, -1.1;
  dq << 0.3, 2.0;
  computeKinematics(m, d, q);
  computeKinematicsDerivatives(m, d, dq);
  computeKinematics(m2, d2, Vec<2>(q));
  computeKinematicsDerivatives(m2, d2, Vec<2>(dq));
  EXPECT_EQ((d.J_tip - d2.J_tip).norm(), 0.0);
  EXPECT_EQ((d.dJ_com - d2.dJ_com).norm(), 0.0);
}

TEST(Kinematics, CentreLineEndsAtSegmentEnds) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  Eigen::VectorXd q(2);
  q << 0.9, 1e-10;
  computeKinematics(model, data, q);
  EXPECT_LT((centreLinePoint(model, data, q, 0, 1.0) - data.base.col(1)).norm(), 1e-15);
  EXPECT_LT((centreLinePoint(model, data, q, 1, 1.0) - data.tip).norm(), 1e-15);
  EXPECT_LT((centreLinePoint(model, data, q, 1, 0.0) - data.base.col(1)).norm(), 1e-15);
}

// The frames are chained by products of each segment's turn, not by sin and cos of the summed
// angle: over 16 segments the rounding must not grow beyond a few ulp per segment. Against the
// tip summed in long double with sin and cos of each frame's own angle.
TEST(Kinematics, ChainedFramesKeepTheirRoundingOver16Segments) {
  std::mt19937 rng(7);
  const auto model = test::randomModel(rng, 16);
  FingerData data(model);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(16);
    for (int i = 0; i < 16; ++i) q[i] = trial == 0 ? 1e-3 * (i - 8) : angle(rng);
    computeKinematics(model, data, q);
    long double phi = 0.0L, x = 0.0L, y = 0.0L, length = 0.0L;
    for (int i = 0; i < 16; ++i) {
      const long double qi = q[i], L = model.length[i];
      const long double cosc = qi == 0.0L ? 0.0L : (1.0L - std::cos(qi)) / qi;
      const long double sinc = qi == 0.0L ? 1.0L : std::sin(qi) / qi;
      x += L * (std::cos(phi) * cosc + std::sin(phi) * sinc);  // R(phi) (cosc, sinc)
      y += L * (-std::sin(phi) * cosc + std::cos(phi) * sinc);
      phi += qi;
      length += L;
    }
    EXPECT_NEAR(data.tip.x(), double(x), 1e-14 * double(length)) << trial;
    EXPECT_NEAR(data.tip.y(), double(y), 1e-14 * double(length)) << trial;
  }
}
