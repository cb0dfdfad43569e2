#include <gtest/gtest.h>

#include "test_helpers.hpp"

using namespace softgrip;
using Eigen::VectorXd;

namespace {
// Energy with the work of constant pressures folded in: E = T + V - (alpha.*p).q.
double totalEnergy(const FingerModel& m, FingerData& d, const VectorXd& q, const VectorXd& dq,
                   const VectorXd& p) {
  return energy(m, d, q, dq).total() - m.alpha.cwiseProduct(p).dot(q);
}
}  // namespace

TEST(Integrator, ConservesEnergyWithoutDampingOver10sAt1kHz) {
  auto model = FingerModel::thesis();
  model.damping.setZero();
  FingerData data(model);
  Rk4 rk4(2);
  const VectorXd p = VectorXd::Constant(2, 1.2);
  FingerStateT<Dynamic> x{VectorXd::Zero(2), VectorXd::Zero(2)};
  const double dt = 1e-3;
  const int sub = 25;  // 1 kHz output, RK4 at 25 kHz: the undamped fast mode (~960 rad/s) needs it
  const double E0 = totalEnergy(model, data, x.q, x.dq, p);
  double maxDrift = 0.0, maxKinetic = 0.0;
  for (int k = 0; k < 10000; ++k) {
    for (int s = 0; s < sub; ++s) rk4.step(model, data, x, p, Vec2::Zero(), dt / sub);
    maxDrift = std::max(maxDrift, std::abs(totalEnergy(model, data, x.q, x.dq, p) - E0));
    maxKinetic = std::max(maxKinetic, energy(model, data, x.q, x.dq).kinetic);
  }
  ASSERT_GT(maxKinetic, 1e-4);  // the finger really swings
  EXPECT_LT(maxDrift / maxKinetic, 1e-6) << "drift " << maxDrift << " J, kinetic " << maxKinetic;
}

TEST(Integrator, EnergyDecreasesAtTheDampingRate) {
  std::mt19937 rng(20);
  const auto model = test::randomModel(rng, 2);
  FingerData data(model);
  Rk4 rk4(2);
  const VectorXd p = VectorXd::Constant(2, 0.9);
  FingerStateT<Dynamic> x{VectorXd::Constant(2, -0.2), VectorXd::Constant(2, 1.0)};
  const double h = 2e-5;
  const double E0 = totalEnergy(model, data, x.q, x.dq, p);
  // Dissipated work int dq^T D dq dt by the trapezoidal rule on the same fine grid.
  double dissipated = 0.0;
  double prevPower = x.dq.dot(model.damping.cwiseProduct(x.dq));
  for (int k = 0; k < 50000; ++k) {  // 1 s
    rk4.step(model, data, x, p, Vec2::Zero(), h);
    const double power = x.dq.dot(model.damping.cwiseProduct(x.dq));
    dissipated += 0.5 * h * (power + prevPower);
    prevPower = power;
  }
  const double E1 = totalEnergy(model, data, x.q, x.dq, p);
  ASSERT_GT(dissipated, 0.0);
  EXPECT_NEAR(E0 - E1, dissipated, 1e-6 * dissipated);
}

TEST(Integrator, SubstepsFollowTheStiffnessOfTheModel) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  const VectorXd zero = VectorXd::Zero(2);
  const double rate = fastestRate(model, data, zero);
  EXPECT_GT(rate, 1e4);  // the fast damped mode of the point-mass model
  const int sub = rk4Substeps(model, zero, 1e-3);
  EXPECT_GE(sub * 2.0, rate * 1e-3);
  // With those sub-steps the straight finger under pressure does not blow up ...
  FingerStateT<Dynamic> x{zero, zero};
  Rk4 rk4(2);
  for (int k = 0; k < 1000 * sub; ++k)
    rk4.step(model, data, x, VectorXd::Constant(2, 1.0).eval(), Vec2::Zero(), 1e-3 / sub);
  EXPECT_TRUE(x.q.allFinite());
  EXPECT_LT(x.dq.norm(), 1.0);
  // ... and with a quarter of them it does: the bound is not loose by a large factor.
  FingerStateT<Dynamic> y{zero, zero};
  const int few = std::max(1, sub / 4);
  for (int k = 0; k < 200 * few && y.q.allFinite() && y.q.norm() < 1e3; ++k)
    rk4.step(model, data, y, VectorXd::Constant(2, 1.0).eval(), Vec2::Zero(), 1e-3 / few);
  EXPECT_FALSE(y.q.allFinite() && y.q.norm() < 1e3);
}

namespace {
// Thesis validation pressures (section 4.2.1), held per millisecond.
Eigen::MatrixXd validationPressures(double T) {
  const int k = static_cast<int>(std::lround(T * 1000));
  Eigen::MatrixXd P(k, 2);
  for (int i = 0; i < k; ++i) {
    const double t = i * 1e-3;
    P(i, 0) = 0.8 + 0.4 * std::sin(3 * t);
    P(i, 1) = 0.8 + 0.4 * std::sin(3 * t + 1.57);
  }
  return P;
}
}  // namespace

TEST(Ros2, ConvergesAtSecondOrderToTheRk4Reference) {
  const auto model = FingerModel2::thesis();
  const Eigen::MatrixXd P = validationPressures(2.0), none;
  const Vec<2> z = Vec<2>::Zero();
  const auto ref = simulateOpenLoop<2>(model, z, z, P, none, 1e-3, 40, Method::Rk4);
  double err[3];
  int k = 0;
  for (int sub : {1, 2, 4}) {
    const auto tr = simulateOpenLoop<2>(model, z, z, P, none, 1e-3, sub, Method::Ros2);
    err[k++] = (tr.q - ref.q).cwiseAbs().maxCoeff();
  }
  EXPECT_LT(err[0], 1e-3);  // 1 ms steps: well below flex-sensor noise
  EXPECT_NEAR(err[0] / err[1], 4.0, 0.8);
  EXPECT_NEAR(err[1] / err[2], 4.0, 0.8);
}

TEST(Ros2, StableAtOneMillisecondWhereRk4NeedsThousandsOfSubsteps) {
  const int n = 4;
  const FingerModel model(Eigen::VectorXd::Constant(n, 0.05), Eigen::VectorXd::Constant(n, 0.02),
                          Eigen::VectorXd::Constant(n, 0.08), Eigen::VectorXd::Constant(n, 0.003),
                          Eigen::VectorXd::Constant(n, 0.07));
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  ASSERT_GT(rk4Substeps(model, z, 1e-3), 1000);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Constant(10000, n, 1.0), none;
  const auto tr = simulateOpenLoop<Dynamic>(model, z, z, P, none, 1e-3, 1, Method::Ros2);
  ASSERT_TRUE(tr.q.allFinite());
  // Settles at the static equilibrium: K q + G(q) = alpha p.
  FingerData data(model);
  const Eigen::VectorXd q = tr.q.bottomRows(1).transpose();
  computeDynamics(model, data, q, z);
  const Eigen::VectorXd residual = model.stiffness.cwiseProduct(q) + data.G - model.alpha;
  EXPECT_LT(residual.norm(), 1e-6);
}

// The one ROS2 step rule (ros2.hpp): the fewest steps of at most max_step covering dt.
TEST(Ros2, StepRuleIsTheFewestStepsNoLongerThanTheMaximum) {
  for (double max_step : {kRos2MaxStepFree, kRos2MaxStepContact})
    for (double dt : {1e-5, 1e-4, 5e-4, 1e-3, 1.5e-3, 2e-3, 1e-2, 0.0123}) {
      const int n = ros2Substeps(dt, max_step);
      ASSERT_GE(n, 1);
      EXPECT_LE(dt / n, max_step * (1 + 1e-9)) << dt << " / " << max_step;  // short enough
      if (n > 1) EXPECT_GT(dt / (n - 1), max_step) << dt << " / " << max_step;  // and no more
    }
  // the rig's sample period: one free-motion step, two with the contact rule
  EXPECT_EQ(ros2Substeps(1e-3, kRos2MaxStepFree), 1);
  EXPECT_EQ(ros2Substeps(1e-3, kRos2MaxStepContact), 2);
  // simulateOpenLoop's default follows the free-motion rule
  const FingerModelT<2> model = FingerModelT<2>::thesis();
  EXPECT_EQ(defaultSubsteps<2>(model, Vec2::Zero(), 2.5e-3, Method::Ros2), 3);
}
