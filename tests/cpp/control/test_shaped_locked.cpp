// The shaped-and-locked gripper controller (chapter 7): passive decomposition, regressors,
// gripping spring, closed loop on two ideal fingers, faults, allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <array>
#include <random>

#include "softgrip/control/controller_factory.hpp"
#include "softgrip/control/gripping_spring.hpp"
#include "softgrip/control/passive_decomposition.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"
#include "test_helpers.hpp"

namespace softgrip {
namespace {

using test::heapAllocationsDuring;
using Vec4 = Eigen::Vector4d;

Mat2 randomSpd(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Mat2 A;
  A << n(rng), n(rng), n(rng), n(rng);
  return A * A.transpose() + 0.1 * Mat2::Identity();
}

Vec2 randomVec(std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  return Vec2(n(rng), n(rng));
}

// ---------------------------------------------------------------- passive decomposition

TEST(PassiveDecomposition, SInverseIsTheInverse) {
  std::mt19937 rng(1);
  for (int k = 0; k < 200; ++k) {
    const PassiveDecomposition d(randomSpd(rng), randomSpd(rng));
    EXPECT_LT((d.S() * d.Sinv() - Mat4::Identity()).norm(), 1e-10) << "sample " << k;
    EXPECT_LT((d.Sinv() * d.S() - Mat4::Identity()).norm(), 1e-10) << "sample " << k;
  }
}

TEST(PassiveDecomposition, KineticEnergyIsLockedPlusShaped) {
  std::mt19937 rng(2);
  for (int k = 0; k < 200; ++k) {
    const Mat2 M1 = randomSpd(rng), M2 = randomSpd(rng);
    const PassiveDecomposition d(M1, M2);
    const Vec2 v1 = randomVec(rng), v2 = randomVec(rng);
    const double tips = 0.5 * v1.dot(M1 * v1) + 0.5 * v2.dot(M2 * v2);
    const Vec2 vL = d.lockedVelocity(v1, v2), vE = d.shapedVelocity(v1, v2);
    // M_E from its definition, (M1^-1 + M2^-1)^-1, not from the class's product form.
    const Mat2 ME = (M1.inverse() + M2.inverse()).inverse();
    const double split = 0.5 * vL.dot((M1 + M2) * vL) + 0.5 * vE.dot(ME * vE);
    EXPECT_NEAR(split, tips, 1e-10 * (1.0 + tips)) << "sample " << k;
    EXPECT_LT((d.ME - ME).norm(), 1e-10 * (1.0 + ME.norm()));
    // The same as a matrix identity: S^-T diag(M1, M2) S^-1 = diag(M_L, M_E).
    Mat4 Mt = Mat4::Zero();
    Mt.topLeftCorner<2, 2>() = M1;
    Mt.bottomRightCorner<2, 2>() = M2;
    EXPECT_LT((d.Sinv().transpose() * Mt * d.Sinv() - d.decomposedInertia()).norm(), 1e-9 * (1.0 + Mt.norm()));
  }
}

TEST(PassiveDecomposition, EqualInertiasGiveTheThesisS) {
  std::mt19937 rng(3);
  const Mat2 M = randomSpd(rng);
  const PassiveDecomposition d(M, M);
  Mat4 eq64;  // eq. 6-4 as printed
  eq64 << 0.5, 0, 0.5, 0, 0, 0.5, 0, 0.5, 1, 0, -1, 0, 0, 1, 0, -1;
  EXPECT_LT((d.S() - eq64).norm(), 1e-12);
  EXPECT_LT((midpointDifferenceS() - eq64).norm(), 1e-15);
}

TEST(PassiveDecomposition, ForcesArePowerConjugate) {
  std::mt19937 rng(4);
  for (int k = 0; k < 200; ++k) {
    const PassiveDecomposition d(randomSpd(rng), randomSpd(rng));
    const Vec2 v1 = randomVec(rng), v2 = randomVec(rng), TL = randomVec(rng), TE = randomVec(rng);
    Vec2 F1, F2, TL2, TE2;
    d.tipForces(TL, TE, F1, F2);
    const double tip_power = F1.dot(v1) + F2.dot(v2);
    const double split_power = TL.dot(d.lockedVelocity(v1, v2)) + TE.dot(d.shapedVelocity(v1, v2));
    EXPECT_NEAR(tip_power, split_power, 1e-10 * (1.0 + std::abs(tip_power)));
    d.splitForces(F1, F2, TL2, TE2);  // the inverse map
    EXPECT_LT((TL2 - TL).norm() + (TE2 - TE).norm(), 1e-9 * (1.0 + TL.norm() + TE.norm()));
    // F_tips = S^T T as a matrix product.
    Vec4 T, F;
    T << TL, TE;
    F << F1, F2;
    EXPECT_LT((d.S().transpose() * T - F).norm(), 1e-10 * (1.0 + F.norm()));
  }
}

// The coupling keeps the passivity of the tips' dynamics: if dM_i - 2 C_i is skew-symmetric,
// so is d/dt diag(M_L, M_E) - 2 Cbar. d/dt M_E by central differences along (dM1, dM2).
TEST(PassiveDecomposition, CouplingTermsKeepSkewSymmetry) {
  std::mt19937 rng(5);
  for (int k = 0; k < 50; ++k) {
    const Mat2 M1 = randomSpd(rng), M2 = randomSpd(rng);
    Mat2 dM1 = randomSpd(rng) - randomSpd(rng), dM2 = randomSpd(rng) - randomSpd(rng);
    dM1 = 0.5 * (dM1 + dM1.transpose()).eval();
    dM2 = 0.5 * (dM2 + dM2.transpose()).eval();
    const double w1 = randomVec(rng).x(), w2 = randomVec(rng).x();
    Mat2 Sk;
    Sk << 0, 1, -1, 0;
    const Mat2 C1 = 0.5 * dM1 + w1 * Sk, C2 = 0.5 * dM2 + w2 * Sk;
    const PassiveDecomposition d(M1, M2);
    const double h = 1e-6;
    const PassiveDecomposition dp(M1 + h * dM1, M2 + h * dM2), dm(M1 - h * dM1, M2 - h * dM2);
    Mat4 dMbar = (dp.decomposedInertia() - dm.decomposedInertia()) / (2 * h);
    const Mat4 N = dMbar - 2.0 * d.coupling(dM1, dM2, C1, C2);
    EXPECT_LT((N + N.transpose()).norm(), 1e-6 * (1.0 + dMbar.norm())) << "sample " << k;
  }
}

TEST(PassiveDecomposition, TipInertiaCarriesTheFingersKineticEnergy) {
  const FingerModel2 f = FingerModel2::thesis();
  FingerData2 d(f);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(0.3, 1.5);
  for (int k = 0; k < 50; ++k) {
    const Vec2 q(u(rng), u(rng)), dq = randomVec(rng);
    computeDynamics(f, d, q, dq);
    const Mat2 J = d.J_tip;
    const Vec2 v = J * dq;
    const double joint = 0.5 * dq.dot(d.M * dq);
    EXPECT_NEAR(0.5 * v.dot(tipInertia(d.M, J) * v), joint, 1e-9 * joint);
  }
}

// ---------------------------------------------------------------- regressors

Vec4 randomAngles(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.2, 1.6);
  return Vec4(u(rng), u(rng), u(rng), u(rng));
}

// Tip i in the gripper frame from the model layer's kinematics (an independent path).
Vec2 gripperTip(const GripperFrame& frame, int i, const FingerModel2& f, const Vec2& q) {
  FingerData2 d(f);
  computeKinematics(f, d, q);
  return frame.pointToGripper(i, d.tip);
}

FingerModel2 withLengths(const Vec2& L) {
  FingerModel2 f = FingerModel2::thesis();
  f.length = L;
  return f;
}

TEST(GripperRegressors, PositionRegressorGivesMidpointAndDifference) {
  const GripperFrame frame{0.2};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> len(0.04, 0.1);
  for (int k = 0; k < 100; ++k) {
    const Vec4 q = randomAngles(rng), L(len(rng), len(rng), len(rng), len(rng));
    Mat24 YL, YE;
    Vec2 cL, cE;
    lockedShapedPositionRegressors(frame, q, YL, YE, cL, cE);
    const Vec2 x1 = gripperTip(frame, 0, withLengths(L.head<2>()), q.head<2>());
    const Vec2 x2 = gripperTip(frame, 1, withLengths(L.tail<2>()), q.tail<2>());
    EXPECT_LT((YL * L + cL - 0.5 * (x1 + x2)).norm(), 1e-12);
    EXPECT_LT((YE * L + cE - (x1 - x2)).norm(), 1e-12);
  }
}

TEST(GripperRegressors, VelocityRegressorIsTheRateOfTheMidpointAndDifference) {
  const GripperFrame frame{0.2};
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> len(0.04, 0.1);
  for (int k = 0; k < 100; ++k) {
    const Vec4 q = randomAngles(rng), L(len(rng), len(rng), len(rng), len(rng));
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec4 dq(n(rng), n(rng), n(rng), n(rng));
    Mat24 YLk, YEk;
    lockedShapedVelocityRegressors(q, dq, YLk, YEk);
    const double h = 1e-6;
    auto XLE = [&](const Vec4& qq, Vec2& XL, Vec2& XE) {
      const Vec2 x1 = gripperTip(frame, 0, withLengths(L.head<2>()), qq.head<2>());
      const Vec2 x2 = gripperTip(frame, 1, withLengths(L.tail<2>()), qq.tail<2>());
      XL = 0.5 * (x1 + x2);
      XE = x1 - x2;
    };
    Vec2 XLp, XEp, XLm, XEm;
    XLE(q + h * dq, XLp, XEp);
    XLE(q - h * dq, XLm, XEm);
    EXPECT_LT((YLk * L - (XLp - XLm) / (2 * h)).norm(), 1e-7);
    EXPECT_LT((YEk * L - (XEp - XEm) / (2 * h)).norm(), 1e-7);
  }
}

// Y_Lr theta and Y_Er theta against the fingers' inverse dynamics mapped to the tips.
TEST(GripperRegressors, DynamicRegressorsGiveTheLockedAndShapedInverseDynamics) {
  const FingerModel2 f1 = test::scaledEstimate(0.8), f2 = test::scaledEstimate(1.3);
  FingerData2 d1(f1), d2(f2), r1(f1), r2(f2);
  std::mt19937 rng(9);
  for (int k = 0; k < 100; ++k) {
    const Vec4 q = randomAngles(rng);
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec4 dq(n(rng), n(rng), n(rng), n(rng)), ddq(n(rng), n(rng), n(rng), n(rng));
    const Vec2 tau1 = inverseDynamics(f1, d1, Vec2(q.head<2>()), Vec2(dq.head<2>()), Vec2(ddq.head<2>()));
    const Vec2 tau2 = inverseDynamics(f2, d2, Vec2(q.tail<2>()), Vec2(dq.tail<2>()), Vec2(ddq.tail<2>()));
    const Mat2 J1 = mirrorRows(0, d1.J_tip), J2 = mirrorRows(1, d2.J_tip);
    const Vec2 F1 = J1.transpose().inverse() * tau1, F2 = J2.transpose().inverse() * tau2;
    const Mat26 W1 = J1.transpose().inverse() * dynamicRegressor(f1, r1, Vec2(q.head<2>()), Vec2(dq.head<2>()),
                                                                  Vec2(dq.head<2>()), Vec2(ddq.head<2>()));
    const Mat26 W2 = J2.transpose().inverse() * dynamicRegressor(f2, r2, Vec2(q.tail<2>()), Vec2(dq.tail<2>()),
                                                                  Vec2(dq.tail<2>()), Vec2(ddq.tail<2>()));
    Mat212 YLr, YEr;
    lockedShapedDynamicRegressors(W1, W2, YLr, YEr);
    Eigen::Matrix<double, 12, 1> theta;
    theta << dynamicParameters(f1), dynamicParameters(f2);
    const double scale = 1.0 + F1.norm() + F2.norm();
    EXPECT_LT((YLr * theta - (F1 + F2)).norm(), 1e-9 * scale);
    EXPECT_LT((YEr * theta - 0.5 * (F1 - F2)).norm(), 1e-9 * scale);
  }
}

// ---------------------------------------------------------------- the controller, open loop

MeasurementT<4> gripperMeasurement(double t, const Vec4& q, const Vec4* dq = nullptr) {
  MeasurementT<4> m;
  m.t = t;
  m.q = q;
  m.p = Vec4::Zero();
  m.dq = dq ? *dq : Vec4::Zero();
  m.has_dq = dq != nullptr;
  return m;
}

ShapedLockedGains exactGains() {
  ShapedLockedGains g;
  g.singularity_damping = 1e-9;  // J^+ = J^-1 to rounding
  g.p_max = 1e6;                 // nothing clips
  return g;
}

int signal(const ShapedLockedController& c, const std::string& name) {
  const int i = c.signals().index(name);
  EXPECT_GE(i, 0) << name;
  return i;
}

Vec4 torques(const ShapedLockedController& c) {
  const int i = signal(c, "tau_f1s1");
  return c.signals().values().segment<4>(i);
}

// On the reference (zero errors) with the exact model and zero force estimates, the torque is
// each finger's inverse dynamics at the joint accelerations that give the reference's tip
// accelerations: this checks the mirror, S0^-1, J^+, the regressors, S0^T and J^T together.
TEST(ShapedLockedController, TorqueOnTheReferenceIsEachFingersInverseDynamics) {
  const FingerModel2 f = FingerModel2::thesis();
  const GripperFrame frame{0.2};
  std::mt19937 rng(10);
  for (int k = 0; k < 20; ++k) {
    ShapedLockedController c(f, f, frame, exactGains());
    const Vec4 q = randomAngles(rng);
    std::normal_distribution<double> n(0.0, 1.0);
    const Vec4 dq(n(rng), n(rng), n(rng), n(rng)), ddq(n(rng), n(rng), n(rng), n(rng));
    FingerData2 d1(f), d2(f);
    const Vec2 tau1 = inverseDynamics(f, d1, Vec2(q.head<2>()), Vec2(dq.head<2>()), Vec2(ddq.head<2>()));
    const Vec2 tau2 = inverseDynamics(f, d2, Vec2(q.tail<2>()), Vec2(dq.tail<2>()), Vec2(ddq.tail<2>()));
    computeKinematicsDerivatives(f, d1, Vec2(dq.head<2>()));
    computeKinematicsDerivatives(f, d2, Vec2(dq.tail<2>()));
    // Tip positions, rates, accelerations in the gripper frame.
    const Vec2 x1 = frame.pointToGripper(0, d1.tip), x2 = frame.pointToGripper(1, d2.tip);
    const Vec2 v1 = GripperFrame::vectorToGripper(0, d1.J_tip * dq.head<2>());
    const Vec2 v2 = GripperFrame::vectorToGripper(1, d2.J_tip * dq.tail<2>());
    const Vec2 a1 = GripperFrame::vectorToGripper(0, d1.J_tip * ddq.head<2>() + d1.dJ_tip * dq.head<2>());
    const Vec2 a2 = GripperFrame::vectorToGripper(1, d2.J_tip * ddq.tail<2>() + d2.dJ_tip * dq.tail<2>());
    GripperReference r;
    r.xL = 0.5 * (x1 + x2); r.dxL = 0.5 * (v1 + v2); r.ddxL = 0.5 * (a1 + a2);
    r.xE = x1 - x2;         r.dxE = v1 - v2;         r.ddxE = a1 - a2;
    const MeasurementT<4> m = gripperMeasurement(0.0, q, &dq);
    c.reset(m);
    c.step(1e-3, m, r);
    ASSERT_EQ(c.fault(), ControllerFault::Ok);
    Vec4 expected;
    expected << tau1, tau2;
    EXPECT_LT((torques(c) - expected).norm(), 1e-7 * (1.0 + expected.norm())) << "sample " << k;
  }
}

// ---------------------------------------------------------------- gripping spring

TEST(GrippingSpring, StiffnessFollowsTheFrictionRule) {
  // 2 mu N >= s m g with N = K_s w: the thesis object (20 g, 20 mm), mu 0.5, s 2.
  const double m = 0.020, mu = 0.5, w = 0.020, s = 2.0, g = 9.81;
  const double Ks = grippingSpringStiffness(m, mu, w, s, g);
  EXPECT_NEAR(Ks, 2.0 * 0.020 * 9.81 / (2.0 * 0.5 * 0.020), 1e-12);  // 19.62 N/m
  // The friction the resulting squeeze can carry holds exactly s times the weight.
  const double normal = Ks * w;
  EXPECT_NEAR(2.0 * mu * normal, s * m * g, 1e-12);
  // Heavier, more slippery, narrower: stiffer, in proportion.
  EXPECT_NEAR(grippingSpringStiffness(2 * m, mu, w, s, g), 2 * Ks, 1e-12);
  EXPECT_NEAR(grippingSpringStiffness(m, mu / 2, w, s, g), 2 * Ks, 1e-12);
  EXPECT_NEAR(grippingSpringStiffness(m, mu, w / 2, s, g), 2 * Ks, 1e-12);
}

TEST(GrippingSpring, BadArgumentsAreNamed) {
  auto message = [](auto f) {
    try { f(); } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no throw");
  };
  EXPECT_NE(message([] { grippingSpringStiffness(-1, 0.5, 0.02); }).find("max_object_mass"), std::string::npos);
  EXPECT_NE(message([] { grippingSpringStiffness(0.02, 0.0, 0.02); }).find("friction_coefficient"), std::string::npos);
  EXPECT_NE(message([] { grippingSpringStiffness(0.02, 0.5, 0.0); }).find("grasp_width"), std::string::npos);
  EXPECT_NE(message([] { grippingSpringStiffness(0.02, 0.5, 0.02, 0.5); }).find("safety_factor"), std::string::npos);
  EXPECT_NE(message([] { grippingSpringStiffness(0.02, 0.5, 0.02, 2, NAN); }).find("gravity"), std::string::npos);
}

TEST(GrippingSpring, Eq663PullsTheTipsTogether) {
  const Vec2 x1(0.03, 0.08), x2(-0.01, 0.09);
  Vec2 f1, f2;
  grippingSpringForces(10.0, x1, x2, f1, f2);
  EXPECT_GT(f1.dot(x2 - x1), 0.0);  // tip 1 towards tip 2
  EXPECT_GT(f2.dot(x1 - x2), 0.0);  // tip 2 towards tip 1
  EXPECT_LT((f1 + f2).norm(), 1e-15);  // no net (locked) force
  EXPECT_NEAR(f1.norm(), 10.0 * (x2 - x1).norm(), 1e-12);
}

// In the controller the spring adds J_i^T f_i to the torque, f_i of eq. 6-63 from the tips.
TEST(GrippingSpring, ControllerAddsTheSpringAtTheTips) {
  const FingerModel2 f = FingerModel2::thesis();
  const GripperFrame frame{0.2};
  ShapedLockedGains g0 = exactGains(), gs = exactGains();
  gs.gripping_stiffness = 25.0;
  ShapedLockedController c0(f, f, frame, g0), cs(f, f, frame, gs);
  const Vec4 q(0.9, 1.1, 0.7, 1.3), dq(0.1, -0.2, 0.3, 0.0);
  const MeasurementT<4> m = gripperMeasurement(0.0, q, &dq);
  GripperReference r;
  r.xL = Vec2(0.005, 0.08);
  r.xE = Vec2(0.02, 0.0);
  c0.reset(m);
  cs.reset(m);
  c0.step(1e-3, m, r);
  cs.step(1e-3, m, r);
  FingerData2 d1(f), d2(f);
  computeKinematics(f, d1, Vec2(q.head<2>()));
  computeKinematics(f, d2, Vec2(q.tail<2>()));
  const Vec2 x1 = frame.pointToGripper(0, d1.tip), x2 = frame.pointToGripper(1, d2.tip);
  const Vec2 f1 = 25.0 * (x2 - x1), f2 = -25.0 * (x2 - x1);  // eq. 6-63 written out
  Vec4 expected;
  expected << (mirrorRows(0, d1.J_tip).transpose() * f1), (mirrorRows(1, d2.J_tip).transpose() * f2);
  EXPECT_LT((torques(cs) - torques(c0) - expected).norm(), 1e-9);
  const int gi = signal(cs, "grip_force_x");
  EXPECT_NEAR(cs.signals()[gi], f1.x(), 1e-12);
  EXPECT_NEAR(cs.signals()[gi + 1], f1.y(), 1e-12);
}

// F_E must not integrate the squeeze away: with the spring on, a shaped error ALONG the grasp
// axis (the tips held apart by an object) leaves F_E's axial part at zero; across it, F_E moves.
TEST(ShapedLockedController, ShapedForceEstimateNeverActsAlongTheGraspAxis) {
  const FingerModel2 f = FingerModel2::thesis();
  const GripperFrame frame{0.2};
  ShapedLockedGains g = exactGains();
  g.gripping_stiffness = 20.0;
  g.P_E = 0.01;  // fast, so that a wrong projection shows in 500 steps
  ShapedLockedController c(f, f, frame, g), free(f, f, frame, [&] { auto h = g; h.gripping_stiffness = 0; return h; }());
  const Vec4 q(0.9, 1.1, 0.9, 1.1);  // symmetric: the grasp axis is x
  const MeasurementT<4> m = gripperMeasurement(0.0, q);
  FingerData2 d(f);
  computeKinematics(f, d, Vec2(q.head<2>()));
  const Vec2 x1 = frame.pointToGripper(0, d.tip), x2 = frame.pointToGripper(1, d.tip);
  GripperReference r;
  r.xL = 0.5 * (x1 + x2);
  r.xE = (x1 - x2) - Vec2(0.005, 0.002);  // the reference asks for 5 mm narrower, 2 mm tilt
  c.reset(m);
  free.reset(m);
  for (int k = 0; k < 500; ++k) {
    MeasurementT<4> mk = m;
    mk.t = k * 1e-3;
    c.step(1e-3, mk, r);
    free.step(1e-3, mk, r);
  }
  const Vec2 axis = (x1 - x2).normalized();
  EXPECT_LT(std::abs(c.forceShapedHat().dot(axis)), 1e-12);
  EXPECT_GT(std::abs(c.forceShapedHat().y()), 1e-3);            // across the axis it integrates
  EXPECT_GT(std::abs(free.forceShapedHat().dot(axis)), 1e-3);   // and without the spring along it too
}

// ---------------------------------------------------------------- closed loop, two free fingers

// The thesis references (eqs. 6-64, 6-65), gripper frame [m].
GripperReference thesisReference(double t) {
  GripperReference r;
  const double s = std::sin(3 * t), c = std::cos(3 * t);
  r.xL = Vec2(0.010 + 0.010 * s, 0.081 - 0.017 * s);
  r.dxL = Vec2(0.030 * c, -0.051 * c);
  r.ddxL = Vec2(-0.090 * s, 0.153 * s);
  r.xE = Vec2(0.020, 0.0);
  return r;
}

constexpr double kPathPMax = 3.0;  // [bar] what the printed thesis path needs (see below)

// Newton on the PCC tip (finger frame), warm-started; false if it does not converge.
bool inverseKinematics(const FingerModel2& f, const Vec2& target, Vec2& q) {
  FingerData2 d(f);
  for (int it = 0; it < 100; ++it) {
    computeKinematics(f, d, q);
    const Vec2 r = d.tip - target;
    if (r.norm() < 1e-12) return true;
    q -= d.J_tip.inverse() * r;
  }
  computeKinematics(f, d, q);
  return (d.tip - target).norm() < 1e-9;
}

// Both tips of the thesis path, over one period, reachable: IK converges, and the statics
// K q + G(q) = alpha p hold it with 0 <= p <= p_max (2 bar) on every segment.
TEST(ShapedLockedClosedLoop, ThesisReferenceIsReachable) {
  const FingerModel2 f = FingerModel2::thesis();
  const GripperFrame frame{0.2};
  FingerData2 d(f);
  Vec2 q[2] = {Vec2(0.8, 1.0), Vec2(0.8, 1.0)};
  double p_lo = 1e9, p_hi = -1e9;
  std::array<double, 5> worst{};
  for (double t = 0.0; t <= 2 * M_PI / 3; t += 0.01) {
    const GripperReference r = thesisReference(t);
    for (int i = 0; i < 2; ++i) {
      const Vec2 tip = r.xL + (i == 0 ? 0.5 : -0.5) * r.xE;
      ASSERT_TRUE(inverseKinematics(f, frame.pointToFinger(i, tip), q[i])) << "t " << t << " finger " << i + 1;
      computeDynamics(f, d, q[i], Vec2(Vec2::Zero()));
      const Vec2 p = (f.stiffness.cwiseProduct(q[i]) + d.G).cwiseQuotient(f.alpha);
      p_lo = std::min(p_lo, p.minCoeff());
      if (p.maxCoeff() > p_hi) worst = {t, double(i + 1), p.maxCoeff(), q[i][0], q[i][1]};
      p_hi = std::max(p_hi, p.maxCoeff());
    }
  }
  // As printed the path is NOT reachable with the rig's 2 bar: finger 1 at the top of the path
  // (X_L = (20, 64) mm, its tip 70 mm in and 64 mm down from its base) must curl its second
  // segment to 2.5 rad, which needs 2.87 bar (no other IK branch needs less: a grid search over
  // both angles finds 2.85 bar at best). The closed-loop tests run the printed path with
  // p_max = 3 bar on both the plants and the controller.
  EXPECT_GE(p_lo, 0.0);
  EXPECT_GT(p_hi, 2.0);
  EXPECT_LE(p_hi, kPathPMax);
  std::printf("thesis path statics: pressures in [%.3f, %.3f] bar; highest at t = %.2f s, finger %.0f "
              "(%.3f bar, q = %.3f, %.3f rad)\n", p_lo, p_hi, worst[0], worst[1], worst[2], worst[3], worst[4]);
}

struct GripperRun {
  double rmse_L = 0, rmse_E = 0;           // true tips, t >= t_skip [m]
  double rmse_L_x = 0, rmse_L_y = 0, rmse_E_x = 0, rmse_E_y = 0;
  double length_error = 0;  // |L_hat - L| at the end [m]
};

// Two IdealRig2 (the exact model as plants) stepped side by side, no object, no spring.
GripperRun runGripper(ShapedLockedGains gains, double estimate_factor, bool exact_rates,
                      double length_factor = 1.0, double duration = 8.0, double t_skip = 2.0,
                      const Vec2& tip_force = Vec2::Zero(), ShapedLockedController* keep = nullptr) {
  gains.p_max = kPathPMax;
  const FingerModel2 truth = FingerModel2::thesis();
  FingerModel2 est = test::scaledEstimate(estimate_factor);
  est.length *= length_factor;
  const GripperFrame frame{0.2};
  IdealRigConfig rc;
  rc.integrator = Method::Ros2;
  rc.p_max = kPathPMax;
  IdealRigConfig rc1 = rc, rc2 = rc;  // the same force on both tips, gripper frame
  rc1.tip_force = GripperFrame::vectorToFinger(0, tip_force);
  rc2.tip_force = GripperFrame::vectorToFinger(1, tip_force);
  IdealRig2 rig1(truth, rc1), rig2(truth, rc2);
  const GripperReference r0 = thesisReference(0.0);
  Vec2 q1(0.8, 1.0), q2(0.8, 1.0);
  inverseKinematics(truth, frame.pointToFinger(0, Vec2(r0.xL + 0.5 * r0.xE)), q1);
  inverseKinematics(truth, frame.pointToFinger(1, Vec2(r0.xL - 0.5 * r0.xE)), q2);
  rig1.reset(q1);
  rig2.reset(q2);
  ShapedLockedController c(est, est, frame, gains);
  auto measure = [&] {
    MeasurementT<4> m;
    const auto &m1 = rig1.measurement(), &m2 = rig2.measurement();
    m.t = m1.t;
    m.q << m1.q, m2.q;
    m.p << m1.p, m2.p;
    m.dq << m1.dq, m2.dq;
    m.has_dq = exact_rates;
    m.tips[0] = m1.tips[0];
    m.tips[0].x = frame.pointToGripper(0, m1.tips[0].x);
    m.tips[1] = m2.tips[0];
    m.tips[1].x = frame.pointToGripper(1, m2.tips[0].x);
    return m;
  };
  c.reset(measure());
  const double dt = 1e-3;
  const int steps = int(std::lround(duration / dt));
  GripperRun out;
  double sL[2] = {0, 0}, sE[2] = {0, 0};
  int count = 0;
  for (int k = 0; k < steps; ++k) {
    const MeasurementT<4> m = measure();
    const GripperReference r = thesisReference(m.t);
    const Vec<4> p = c.step(dt, m, r);
    rig1.setCommand(p.head<2>());
    rig2.setCommand(p.tail<2>());
    rig1.advance();
    rig2.advance();
    const GripperReference ra = thesisReference(rig1.time());
    const Vec2 x1 = frame.pointToGripper(0, rig1.tip()), x2 = frame.pointToGripper(1, rig2.tip());
    const Vec2 eL = 0.5 * (x1 + x2) - ra.xL, eE = (x1 - x2) - ra.xE;
    if (rig1.time() >= t_skip) {
      for (int j = 0; j < 2; ++j) {
        sL[j] += eL[j] * eL[j];
        sE[j] += eE[j] * eE[j];
      }
      ++count;
    }
  }
  if (keep) *keep = c;
  out.length_error = (c.lengthHat() - Vec4(truth.length[0], truth.length[1], truth.length[0], truth.length[1])).norm();
  out.rmse_L_x = std::sqrt(sL[0] / count);
  out.rmse_L_y = std::sqrt(sL[1] / count);
  out.rmse_E_x = std::sqrt(sE[0] / count);
  out.rmse_E_y = std::sqrt(sE[1] / count);
  out.rmse_L = std::sqrt((sL[0] + sL[1]) / count);
  out.rmse_E = std::sqrt((sE[0] + sE[1]) / count);
  return out;
}

void print(const char* what, const GripperRun& r) {
  std::printf("%-44s locked RMSE %.3f mm (x %.3f, y %.3f), shaped %.3f mm (x %.3f, y %.3f)\n", what,
              1e3 * r.rmse_L, 1e3 * r.rmse_L_x, 1e3 * r.rmse_L_y, 1e3 * r.rmse_E, 1e3 * r.rmse_E_x,
              1e3 * r.rmse_E_y);
}

// Exact model, rates from the controller's filter (the rig has no velocity sensor).
TEST(ShapedLockedClosedLoop, ExactModelTracksTheThesisPath) {
  const GripperRun r = runGripper(ShapedLockedGains(), 1.0, false);
  print("exact model", r);
  EXPECT_LT(r.rmse_L, 0.5e-3);  // measured 0.21 mm
  EXPECT_LT(r.rmse_E, 0.75e-3);  // measured 0.38 mm
}

TEST(ShapedLockedClosedLoop, AdaptationBeatsNoAdaptationWith70PercentEstimates) {
  const ShapedLockedGains adaptive;
  ShapedLockedGains fixed = adaptive;
  fixed.Gamma_Ld = fixed.Gamma_Ed = 0.0;  // the force estimates stay on in both
  const GripperRun a = runGripper(adaptive, 0.7, false), b = runGripper(fixed, 0.7, false);
  print("70 % estimates, adaptive", a);
  print("70 % estimates, dynamic adaptation off", b);
  EXPECT_LT(a.rmse_L, 0.5 * b.rmse_L);  // measured 1.8 vs 18.9 mm
  EXPECT_LT(a.rmse_E, 0.5 * b.rmse_E);  // measured 1.9 vs 7.1 mm
  EXPECT_LT(a.rmse_L, 3e-3);
  EXPECT_LT(a.rmse_E, 3e-3);
}

// Tables 6.1, 6.2 read in SI on the same plants: they track too (the ideal fingers have no
// noise to excite the stiff gains), with the dynamic estimates at their projection bounds.
TEST(ShapedLockedClosedLoop, ThesisPresetTracksOnIdealFingers) {
  const GripperRun a = runGripper(shapedLockedThesisGains(), 0.7, false);
  print("thesis preset, 70 % estimates", a);
  EXPECT_LT(a.rmse_L, 3e-3);  // measured 1.8 mm
  EXPECT_LT(a.rmse_E, 3e-3);  // measured 2.3 mm
}

// A constant force on both tips (an unmodelled load, gripper frame): the locked force
// estimate (6-31, with the sign the Lyapunov function needs) takes it up, F_L -> f1 + f2.
// Dynamic adaptation off in both runs, so that the force estimate is the only integrator.
TEST(ShapedLockedClosedLoop, LockedForceEstimateTakesUpAConstantTipLoad) {
  const Vec2 f(0.01, 0.02);  // [N] on each tip
  ShapedLockedGains g;
  g.Gamma_Ld = g.Gamma_Ed = 0.0;  // otherwise theta_hat (K, masses) absorbs the load as well
  ShapedLockedGains off = g;
  off.P_L = off.P_E = 1e12;  // no force estimate
  const FingerModel2 f0 = FingerModel2::thesis();
  ShapedLockedController kept(f0, f0, GripperFrame{}, g);
  const GripperRun a = runGripper(g, 1.0, false, 1.0, 12.0, 6.0, f, &kept);
  const GripperRun b = runGripper(off, 1.0, false, 1.0, 12.0, 6.0, f);
  print("0.01, 0.02 N on each tip, force estimate", a);
  print("0.01, 0.02 N on each tip, no force estimate", b);
  std::printf("F_L_hat = (%.4f, %.4f) N, f1 + f2 = (%.4f, %.4f) N\n", kept.forceLockedHat().x(),
              kept.forceLockedHat().y(), 2 * f.x(), 2 * f.y());
  EXPECT_LT(a.rmse_L, 0.2 * b.rmse_L);  // measured 0.51 vs 5.2 mm
  // Still converging after 12 s (P_L = 1 m/N is slow): measured |F_L - 2f| = 0.32 |2f|.
  EXPECT_LT((kept.forceLockedHat() - 2 * f).norm(), 0.5 * (2 * f).norm());
}

// Lengths 10 % short: with the camera tips the length law (6-25) adapts them and the tracking
// improves. The tracking term alone does not identify them (it asks only for a Jacobian good
// enough to track: |L_hat - L| grew from 14 to 26 mm in 8 s while the RMSE fell); with the
// camera prediction term they converge.
TEST(ShapedLockedClosedLoop, CameraTipsAdaptTheLengths) {
  ShapedLockedGains g;
  g.use_camera_tips = true;
  ShapedLockedGains tracking_only = g, off = g;
  tracking_only.prediction_gain = 0.0;
  off.Gamma_Lk = 0.0;
  const GripperRun a = runGripper(g, 1.0, false, 0.9), t = runGripper(tracking_only, 1.0, false, 0.9),
                   b = runGripper(off, 1.0, false, 0.9);
  print("lengths 90 %, camera, length law + prediction", a);
  print("lengths 90 %, camera, length law (6-25) alone", t);
  print("lengths 90 %, camera, lengths fixed", b);
  std::printf("|L_hat - L| at the end: with prediction %.2f mm, 6-25 alone %.2f mm, fixed %.2f mm\n",
              1e3 * a.length_error, 1e3 * t.length_error, 1e3 * b.length_error);
  EXPECT_LT(t.rmse_L, 0.75 * b.rmse_L);  // measured 1.8 vs 3.2 mm
  EXPECT_LT(t.rmse_E, 0.9 * b.rmse_E);   // measured 3.3 vs 4.4 mm
  EXPECT_LT(a.rmse_L, 0.5 * b.rmse_L);  // measured 0.51 vs 3.2 mm
  EXPECT_LT(a.rmse_E, 0.5 * b.rmse_E);  // measured 0.90 vs 4.4 mm
  EXPECT_LT(a.length_error, 1e-3);      // measured 0.11 mm (from 14.4 mm)
}

// ---------------------------------------------------------------- faults, allocation, factory

TEST(ShapedLockedController, NonFiniteInputGivesZeroCommandAndLeavesStateUntouched) {
  const FingerModel2 f = FingerModel2::thesis();
  ShapedLockedGains g;
  g.use_camera_tips = true;
  ShapedLockedController a(f, f, GripperFrame{}, g), b(f, f, GripperFrame{}, g);
  Vec4 q(0.8, 1.0, 0.8, 1.0);
  GripperReference r;
  r.xL = Vec2(0.01, 0.08);
  r.xE = Vec2(0.02, 0.0);
  MeasurementT<4> m = gripperMeasurement(0.0, q);
  a.reset(m);
  b.reset(m);
  for (int k = 0; k < 50; ++k) {
    m.t = k * 1e-3;
    m.q = q + Vec4::Constant(0.01 * std::sin(0.1 * k));
    a.step(1e-3, m, r);
    b.step(1e-3, m, r);
  }
  auto expectFault = [&](const MeasurementT<4>& bad, const GripperReference& rr, double dt, ControllerFault want) {
    const Vec<4> p = a.step(dt, bad, rr);
    EXPECT_EQ(a.fault(), want);
    EXPECT_EQ(p, Vec4::Zero());
  };
  MeasurementT<4> bad = m;
  bad.q[2] = std::numeric_limits<double>::quiet_NaN();
  expectFault(bad, r, 1e-3, ControllerFault::NonFiniteMeasurement);
  bad = m;
  bad.tips[1].valid = true;
  bad.tips[1].x = Vec2(NAN, 0.0);
  expectFault(bad, r, 1e-3, ControllerFault::NonFiniteMeasurement);
  GripperReference rbad = r;
  rbad.ddxE.y() = INFINITY;
  expectFault(m, rbad, 1e-3, ControllerFault::NonFiniteReference);
  expectFault(m, r, 0.0, ControllerFault::InvalidTimeStep);
  // State untouched: the next good step equals that of the twin that never saw the faults.
  m.t = 0.05;
  const Vec<4> pa = a.step(1e-3, m, r), pb = b.step(1e-3, m, r);
  EXPECT_EQ(a.fault(), ControllerFault::Ok);
  EXPECT_EQ(pa, pb);
  EXPECT_EQ(a.thetaLockedHat(), b.thetaLockedHat());
  EXPECT_EQ(a.forceLockedHat(), b.forceLockedHat());
  EXPECT_EQ(a.lengthHat(), b.lengthHat());
}

TEST(ShapedLockedController, StepDoesNotAllocate) {
  const FingerModel2 f = FingerModel2::thesis();
  for (bool camera : {false, true}) {
    ShapedLockedGains g;
    g.use_camera_tips = camera;
    g.gripping_stiffness = 10.0;
    ShapedLockedController c(f, f, GripperFrame{}, g);
    MeasurementT<4> m = gripperMeasurement(0.0, Vec4(0.8, 1.0, 0.8, 1.0));
    GripperReference r;
    r.xL = Vec2(0.01, 0.08);
    r.xE = Vec2(0.02, 0.0);
    c.reset(m);
    const long allocs = heapAllocationsDuring([&] {
      for (int k = 0; k < 200; ++k) {
        m.t = k * 1e-3;
        m.q = Vec4(0.8, 1.0, 0.8, 1.0) + Vec4::Constant(0.2 * std::sin(0.05 * k));
        m.has_dq = k % 2 == 0;
        m.tips[0].valid = m.tips[1].valid = k % 10 == 0;
        m.tips[0].seq = m.tips[1].seq = std::uint32_t(k);
        m.tips[0].t = m.tips[1].t = m.t - 0.02;
        m.tips[0].x = Vec2(0.02, 0.08);
        m.tips[1].x = Vec2(0.0, 0.08);
        if (k == 150) m.q[1] = NAN;
        c.step(1e-3, m, r);
      }
    });
    EXPECT_EQ(allocs, 0) << "camera " << camera;
  }
}

TEST(ShapedLockedController, NameReadsAndFactory) {
  const FingerModel2 f = FingerModel2::thesis();
  auto c = makeGripperController("shaped-locked", f, f, GripperFrame{});
  EXPECT_EQ(c->name(), "shaped-locked");
  EXPECT_EQ(c->reads(), unsigned(kSignalAngles));
  ShapedLockedGains g;
  g.use_camera_tips = true;
  EXPECT_EQ(makeGripperController("shaped-locked", f, f, GripperFrame{}, g)->reads(),
            unsigned(kSignalAngles | kSignalTip));
  EXPECT_EQ(findController("shaped-locked")->space, ReferenceSpace::Gripper);
  try {
    makeGripperController("pid", f, f, GripperFrame{});
    ADD_FAILURE() << "pid built as a gripper controller";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bending-angle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeController<2>("shaped-locked", f), std::invalid_argument);
  EXPECT_THROW(makeTipController<2>("shaped-locked", f), std::invalid_argument);
  ShapedLockedGains bad;
  bad.lambda_1 = 0.0;
  try {
    ShapedLockedController x(f, f, GripperFrame{}, bad);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lambda_1"), std::string::npos) << e.what();
  }
}

TEST(ShapedLockedController, ThesisPresetIsTables61And62) {
  const ShapedLockedGains g = shapedLockedThesisGains();
  EXPECT_EQ(g.kp_L, 200.0);
  EXPECT_EQ(g.kv_L, 3.0);
  EXPECT_EQ(g.Gamma_Lk, 0.0325);
  EXPECT_EQ(g.Gamma_Ld, 0.4);
  EXPECT_EQ(g.P_L, 1.0);
  EXPECT_EQ(g.lambda_1, 20.0);
  EXPECT_EQ(g.k_E, 100.0);
  EXPECT_EQ(g.kd_E, 5.0);
  EXPECT_EQ(g.Gamma_Ed, 0.4);
  EXPECT_EQ(g.P_E, 1.0);
  EXPECT_EQ(g.lambda_2, 20.0);
}

}  // namespace
}  // namespace softgrip

// ---------------------------------------------------------------- the grip-force law

namespace softgrip {
namespace {

// The tip force [N, gripper frame] finger i's torques tau make in slow motion, written out
// from computeDynamics (not the regressor path the controller takes): J^-T (tau - K q - G - D dq).
Vec2 quasiStaticTipForce(const FingerModel2& f, int i, const Vec2& q, const Vec2& dq, const Vec2& tau) {
  FingerData2 d(f);
  computeDynamics(f, d, q, dq);
  const Vec2 rest = tau - d.G - f.stiffness.cwiseProduct(q) - f.damping.cwiseProduct(dq);
  return mirrorRows(i, d.J_tip).transpose().fullPivLu().solve(rest);
}

Vec2 gripperTip(const FingerModel2& f, const GripperFrame& frame, int i, const Vec2& q) {
  FingerData2 d(f);
  computeKinematics(f, d, q);
  return frame.pointToGripper(i, d.tip);
}

// The pressures that make finger i press f_world [N, gripper frame] on the world at (q, dq).
Vec2 pressuresFor(const FingerModel2& f, int i, const Vec2& q, const Vec2& dq, const Vec2& f_world) {
  FingerData2 d(f);
  computeDynamics(f, d, q, dq);
  const Vec2 tau = d.G + f.stiffness.cwiseProduct(q) + f.damping.cwiseProduct(dq) +
                   mirrorRows(i, d.J_tip).transpose() * f_world;
  return tau.cwiseQuotient(f.alpha);
}

ShapedLockedGains gripGains() {
  ShapedLockedGains g = exactGains();
  g.regulate_squeeze = true;
  g.friction_min = 0.6;
  g.grip_margin = 1.5;
  g.grip_force_max = 50.0;
  return g;
}

}  // namespace

// GripForceLaw's target against the need written out: the filter settles on a constant load,
// the reserve shrinks by the load felt beyond the least one, the told mass's prior fades.
TEST(GripForceLaw, TargetIsMarginTimesTheNeedOfTheFeltLoad) {
  GripForceSettings s;
  s.friction_min = 0.4;
  s.margin = 2.0;
  s.force_min = 0.01;
  s.force_max = 100.0;
  s.disturbance_max = 0.5;
  GripForceLaw law(s);
  law.reset();
  const Vec2 weight(0.0, -0.3), accel(0.4, 0.3);  // |a| = 0.5 m/s^2
  for (int k = 0; k < 2000; ++k) law.update(1e-3, weight, accel);
  const double L = 0.3;
  EXPECT_NEAR(law.load().norm(), L, 1e-9);
  // the least load is read after 5 filter time constants: within e^-5 of the settled 0.3 N
  const double full = (L + L / 9.81 * 0.5 + 0.5) / (2 * 0.4);
  EXPECT_LE(law.need(), full + 1e-12);
  EXPECT_GE(law.need(), full - L * std::exp(-5.0) / (2 * 0.4) - 1e-12);
  EXPECT_NEAR(law.target(), 1.2 * 2.0 * law.need(), 1e-12);
  // A force of 0.2 N on the tips is felt: the reserve shrinks by as much; the need grows by
  // its inertial share only.
  const double before = law.need();
  for (int k = 0; k < 2000; ++k) law.update(1e-3, weight + Vec2(0.0, -0.2), accel);
  EXPECT_NEAR(law.need(), before + 0.2 / 9.81 * 0.5 / (2 * 0.4), 1e-6);
  // Beyond the reserve the need grows with the load.
  for (int k = 0; k < 2000; ++k) law.update(1e-3, weight + Vec2(0.0, -0.9), accel);
  EXPECT_NEAR(law.need(), (1.2 + 1.2 / 9.81 * 0.5) / (2 * 0.4), 1e-6);
  // Clipped to the configured maximum.
  s.force_max = 0.5;
  GripForceLaw capped(s);
  capped.reset();
  for (int k = 0; k < 100; ++k) capped.update(1e-3, weight, accel);
  EXPECT_DOUBLE_EQ(capped.target(), 0.5);
}

TEST(GripForceLaw, ToldMassCarriesTheObjectUntilTheLoadIsFelt) {
  GripForceSettings s;
  s.friction_min = 0.5;
  s.object_mass = 0.05;
  s.margin = 1.0;
  s.force_min = 0.0;
  s.prior_fade_time = 0.5;
  GripForceLaw law(s);
  law.reset();
  law.update(1e-3, Vec2::Zero(), Vec2::Zero());
  EXPECT_NEAR(law.need(), 0.05 * 9.81 / 1.0 * std::exp(-1e-3 / 0.5), 1e-12);
  for (int k = 1; k < 5000; ++k) law.update(1e-3, Vec2::Zero(), Vec2::Zero());
  EXPECT_LT(law.need(), 0.05 * 9.81 * std::exp(-9.0));  // 5 s = 10 fade times: gone
}

TEST(GripForceLaw, BadSettingsAreNamed) {
  GripForceSettings s;
  s.friction_min = 0.0;
  EXPECT_THROW({ GripForceLaw law(s); }, std::invalid_argument);
  s = GripForceSettings();
  s.margin = 0.9;
  try {
    GripForceLaw law(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("grip_margin"), std::string::npos);
  }
}

// Whatever the rest of the law asks, the torques make the target squeeze by the told model:
// the internal force along the grasp axis, computed from the commanded torques by an
// independent path (computeDynamics and J^-T), is the target.
TEST(ShapedLockedController, GripLawTorquesMakeTheTargetSqueeze) {
  const FingerModel2 f = FingerModel2::thesis();
  const GripperFrame frame{0.2};
  std::mt19937 rng(23);
  std::normal_distribution<double> n(0.0, 0.3);
  for (int k = 0; k < 20; ++k) {
    ShapedLockedController c(f, f, frame, gripGains());
    const Vec4 q = randomAngles(rng), dq(n(rng), n(rng), n(rng), n(rng));
    MeasurementT<4> m = gripperMeasurement(0.0, q, &dq);
    m.p = Vec4(0.5 + std::abs(n(rng)), 0.5 + std::abs(n(rng)), 0.5 + std::abs(n(rng)), 0.5 + std::abs(n(rng)));
    GripperReference r;
    r.xL = Vec2(0.005, 0.08) + 0.01 * Vec2(n(rng), n(rng));
    r.dxL = Vec2(n(rng), n(rng)) * 0.01;
    r.xE = Vec2(0.02, 0.0);
    c.reset(m);
    for (int s = 0; s < 3; ++s) c.step(1e-3, m, r);  // adaptation has moved the estimates
    ASSERT_EQ(c.fault(), ControllerFault::Ok);
    const Vec4 tau = torques(c);
    const Vec2 x1 = gripperTip(f, frame, 0, q.head<2>()), x2 = gripperTip(f, frame, 1, q.tail<2>());
    const Vec2 a = (x1 - x2).normalized();
    const Vec2 F1 = quasiStaticTipForce(f, 0, q.head<2>(), dq.head<2>(), tau.head<2>());
    const Vec2 F2 = quasiStaticTipForce(f, 1, q.tail<2>(), dq.tail<2>(), tau.tail<2>());
    const double squeeze = 0.5 * (a.dot(F2) - a.dot(F1));
    const double target = c.signals()[signal(c, "squeeze_target")];
    EXPECT_NEAR(squeeze, target, 1e-9 * (1.0 + target)) << "sample " << k;
    EXPECT_GE(target, gripGains().grip_force_min);
  }
}

// The load the pads' friction carries is the sum of the tip forces the pressures make at the
// measured angles, across the grasp axis: pressures built for chosen tip forces give it back,
// and the need from it.
TEST(ShapedLockedController, GripLawFeelsTheLoadThePressuresMake) {
  const FingerModel2 f = FingerModel2::thesis();
  const GripperFrame frame{0.2};
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.2);
  for (int k = 0; k < 10; ++k) {
    ShapedLockedGains g = gripGains();
    ShapedLockedController c(f, f, frame, g);
    const Vec4 q = randomAngles(rng), dq(n(rng), n(rng), n(rng), n(rng));
    const Vec2 f1(n(rng), n(rng)), f2(n(rng), n(rng));  // on the world, gripper frame [N]
    MeasurementT<4> m = gripperMeasurement(0.0, q, &dq);
    m.p << pressuresFor(f, 0, q.head<2>(), dq.head<2>(), f1), pressuresFor(f, 1, q.tail<2>(), dq.tail<2>(), f2);
    GripperReference r;
    r.xL = Vec2(0.005, 0.08);
    r.xE = Vec2(0.02, 0.0);
    r.ddxL = Vec2(0.3, -0.4);
    c.reset(m);
    for (int s = 0; s < 1000; ++s) {  // 50 filter time constants on a frozen measurement
      m.t = s * 1e-3;
      c.step(1e-3, m, r);
    }
    // friction carries the part across the grasp axis (tip 2 to tip 1)
    const Vec2 a = (gripperTip(f, frame, 0, q.head<2>()) - gripperTip(f, frame, 1, q.tail<2>())).normalized();
    const Vec2 across = (f1 + f2) - a * a.dot(f1 + f2);
    const Vec2 load(c.signals()[signal(c, "load_felt_x")], c.signals()[signal(c, "load_felt_y")]);
    EXPECT_LT((load - across).norm(), 1e-9) << "sample " << k;
    const double L = across.norm();
    EXPECT_NEAR(c.signals()[signal(c, "squeeze_need")], (L + L / 9.81 * 0.5) / (2 * g.friction_min), 1e-9);
  }
}

}  // namespace softgrip

namespace softgrip {

// Taking over a grasp already made: a slope-limited command starts at the chambers' pressures,
// not at 0 (from 0 at 20 bar/s the fingers would sag for 0.1 s and let the object go).
TEST(ShapedLockedController, SlopeLimitedCommandStartsAtTheChamberPressures) {
  const FingerModel2 f = FingerModel2::thesis();
  ShapedLockedGains g = exactGains();
  g.p_max = 3.0;
  g.rate_limit = 20.0;
  ShapedLockedController c(f, f, GripperFrame{0.2}, g);
  const Vec4 q(0.9, 1.1, 0.7, 1.3), dq = Vec4::Zero();
  MeasurementT<4> m = gripperMeasurement(0.0, q, &dq);
  m.p = Vec4(1.0, 1.5, 1.2, 0.4);
  GripperReference r;
  r.xL = Vec2(0.0, 0.08);
  r.xE = Vec2(0.02, 0.0);
  c.reset(m);
  const Vec4 p = c.step(1e-3, m, r);
  EXPECT_LE((p - m.p).cwiseAbs().maxCoeff(), 20.0 * 1e-3 + 1e-12);
  // a vented plant (p = 0) still ramps from 0
  m.p.setZero();
  c.reset(m);
  EXPECT_LE(c.step(1e-3, m, r).maxCoeff(), 20.0 * 1e-3 + 1e-12);
}

}  // namespace softgrip
