#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "test_helpers.hpp"

using namespace softgrip;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
VectorXd randomVector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}
}  // namespace

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(10);
  for (int n : {1, 2, 4, 9, 16}) {
    const auto model = test::randomModel(rng, n);
    FingerData data(model);
    for (int trial = 0; trial < 50; ++trial) {
      const VectorXd q = trial == 0 ? VectorXd::Zero(n) : randomVector(rng, n, 3.0);
      computeDynamics(model, data, q, VectorXd::Zero(n).eval());
      EXPECT_LT((data.M - data.M.transpose()).norm(), 1e-18);
      Eigen::SelfAdjointEigenSolver<MatrixXd> es(data.M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "n=" << n;
    }
  }
}

// The dynamic-size assembly adds segment i's terms into the leading (i+1) x (i+1) block
// only; the sums over every segment's whole 2 x n Jacobians (eq. 3-18 as written, plain
// loops) must be the same, whatever n (past 8, where Eigen's products change kernels), and
// the fixed-size path must agree at n = 2.
TEST(Dynamics, DynamicSizeAssemblyIsTheSumOverWholeJacobians) {
  std::mt19937 rng(17);
  for (int n : {1, 2, 3, 8, 9, 16}) {
    const auto model = test::randomModel(rng, n);
    FingerData data(model);
    for (int trial = 0; trial < 10; ++trial) {
      const VectorXd q = randomVector(rng, n, 2.5), dq = randomVector(rng, n, 3.0);
      computeDynamics(model, data, q, dq);
      MatrixXd M = MatrixXd::Zero(n, n), C = MatrixXd::Zero(n, n);
      VectorXd G = VectorXd::Zero(n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          for (int r = 0; r < 2; ++r) G[j] -= model.mass[i] * data.J_com(2 * i + r, j) * model.gravity[r];
          for (int k = 0; k < n; ++k)
            for (int r = 0; r < 2; ++r) {
              M(j, k) += model.mass[i] * data.J_com(2 * i + r, j) * data.J_com(2 * i + r, k);
              C(j, k) += model.mass[i] * data.J_com(2 * i + r, j) * data.dJ_com(2 * i + r, k);
            }
        }
      EXPECT_LT((data.M - M).norm(), 1e-14 * M.norm()) << "n=" << n;
      EXPECT_LT((data.C - C).norm(), 1e-14 * (C.norm() + 1e-12)) << "n=" << n;
      EXPECT_LT((data.G - G).norm(), 1e-14 * (G.norm() + 1e-12)) << "n=" << n;
      if (n == 2) {
        const FingerModelT<2> fixed = model.cast<2>();
        FingerDataT<2> fd(fixed);
        computeDynamics(fixed, fd, Vec<2>(q), Vec<2>(dq));
        EXPECT_LT((fd.M - data.M).norm(), 1e-15 * M.norm());
        EXPECT_LT((fd.C - data.C).norm(), 1e-15 * (C.norm() + 1e-12));
      }
    }
  }
}

TEST(Dynamics, MdotMinusTwoCIsSkewSymmetric) {
  std::mt19937 rng(11);
  for (int n : {1, 2, 4, 9, 16}) {
    const auto model = test::randomModel(rng, n);
    FingerData data(model), dp(model), dm(model);
    for (int trial = 0; trial < 30; ++trial) {
      const VectorXd q = randomVector(rng, n, 2.5), dq = randomVector(rng, n, 3.0);
      computeDynamics(model, data, q, dq);
      const double h = 1e-6;
      computeDynamics(model, dp, (q + h * dq).eval(), dq);
      computeDynamics(model, dm, (q - h * dq).eval(), dq);
      const MatrixXd Mdot = (dp.M - dm.M) / (2 * h);  // M' along the motion, by differences
      const MatrixXd S = Mdot - 2 * data.C;
      EXPECT_LT((S + S.transpose()).norm(), 1e-9 * (1 + Mdot.norm()));
      // and the symmetric part of C equals M'/2 (same law, other side)
      EXPECT_LT((data.C + data.C.transpose() - Mdot).norm(), 1e-9 * (1 + Mdot.norm()));
    }
  }
}

TEST(Dynamics, GravityTorqueIsGradientOfPotential) {
  std::mt19937 rng(12);
  const auto model = test::randomModel(rng, 3);
  FingerData data(model), d(model);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd q = randomVector(rng, 3, 2.0), z = VectorXd::Zero(3);
    computeDynamics(model, data, q, z);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6;
      VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const double dV = (energy(model, d, qp, z).gravity - energy(model, d, qm, z).gravity) / (2 * h);
      EXPECT_NEAR(data.G[j], dV, 1e-9);
    }
  }
}

TEST(Dynamics, RegressorTimesParametersEqualsModelTorque) {
  std::mt19937 rng(13);
  for (int n : {1, 2, 4, 9, 16}) {
    const auto model = test::randomModel(rng, n);
    FingerData data(model);
    for (int trial = 0; trial < 30; ++trial) {
      const VectorXd q = randomVector(rng, n, 2.0), dq = randomVector(rng, n, 3.0),
                     dqr = randomVector(rng, n, 3.0), ddqr = randomVector(rng, n, 20.0);
      const VectorXd viaY = dynamicRegressor(model, data, q, dq, dqr, ddqr) * dynamicParameters(model);
      computeDynamics(model, data, q, dq);
      const VectorXd direct = data.M * ddqr + data.C * dqr + model.damping.cwiseProduct(dqr) +
                              data.G + model.stiffness.cwiseProduct(q);
      EXPECT_LT((viaY - direct).norm(), 1e-14 + 1e-12 * direct.norm());
    }
  }
}

TEST(Dynamics, ForwardAndInverseDynamicsAreInverse) {
  std::mt19937 rng(14);
  const auto model = test::randomModel(rng, 2);
  FingerData data(model);
  for (int trial = 0; trial < 30; ++trial) {
    const VectorXd q = randomVector(rng, 2, 2.0), dq = randomVector(rng, 2, 3.0);
    const VectorXd p = randomVector(rng, 2, 1.0).cwiseAbs();
    const Vec2 f(0.1 * trial / 30.0, -0.05);
    const VectorXd ddq = forwardDynamics(model, data, q, dq, p, f);
    computeKinematics(model, data, q);
    const VectorXd tau = model.alpha.cwiseProduct(p) + data.J_tip.transpose() * f;
    EXPECT_LT((inverseDynamics(model, data, q, dq, ddq) - tau).norm(), 1e-12);
  }
}

TEST(Dynamics, NoNaNAtStraightConfiguration) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  const VectorXd z = VectorXd::Zero(2);
  const VectorXd ddq = forwardDynamics(model, data, z, z, z);
  EXPECT_TRUE(ddq.allFinite());
  EXPECT_TRUE(data.C.allFinite());
  EXPECT_TRUE(data.dJ_com.allFinite());
}

TEST(Model, InvalidParametersNameTheParameter) {
  Eigen::VectorXd ok = Eigen::VectorXd::Constant(2, 0.05), bad = ok;
  bad[1] = -1.0;
  try {
    FingerModel(ok, bad, ok, ok, ok);
    FAIL() << "negative mass accepted";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("mass[1]"), std::string::npos) << e.what();
  }
  bad[1] = std::nan("");
  EXPECT_THROW(FingerModel(bad, ok, ok, ok, ok), InvalidParameter);
  EXPECT_THROW(FingerModel(ok, ok, Eigen::VectorXd::Constant(3, 1.0), ok, ok), InvalidParameter);
  EXPECT_THROW(FingerModel(ok, ok, ok, ok, ok, Vec2(std::nan(""), 0)), InvalidParameter);
  EXPECT_NO_THROW(FingerModel(ok, ok, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2), ok));
}
