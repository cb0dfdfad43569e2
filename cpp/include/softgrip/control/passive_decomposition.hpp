// Passive decomposition of two agents (Lee and Li 2007), the two fingertips of the gripper
// (thesis chapter 7, eqs. 6-1 to 6-4). Each tip i has a task-space inertia M_i(q_i) (2 x 2,
// symmetric positive definite: M_i = J_i^-T M_q,i J_i^-1 from the finger's joint inertia and
// tip Jacobian) and a velocity v_i (gripper frame). The decomposition
//
//   v_L = M_L^-1 (M1 v1 + M2 v2),   v_E = v1 - v2,        [v_L; v_E] = S(q) [v1; v2]
//   S    = [ M_L^-1 M1 , M_L^-1 M2 ;  I , -I ],           M_L = M1 + M2
//   S^-1 = [ I , M_L^-1 M2 ;  I , -M_L^-1 M1 ]            (v1 = v_L + M_L^-1 M2 v_E, ...)
//
// makes the kinetic energy block diagonal:
//   1/2 v1' M1 v1 + 1/2 v2' M2 v2 = 1/2 v_L' M_L v_L + 1/2 v_E' M_E v_E,
//   M_E = (M1^-1 + M2^-1)^-1 = M1 M_L^-1 M2,
// and the forces follow by power conjugacy: F_tips . v_tips = T . [v_L; v_E] for
// F_tips = S^T [T_L; T_E], i.e. T_L = F1 + F2 and T_E = M2 M_L^-1 F1 - M1 M_L^-1 F2.
// For equal inertias S is the thesis's eq. 6-4 (the midpoint and the difference).
//
// Positions. The locked VELOCITY v_L is the inertia-weighted mean; there is no locked
// POSITION whose rate it is (M_L^-1 M1 depends on q, and S dq is not an exact differential in
// general), so no position error can be built on it. The thesis's references X_L, X_E are the
// midpoint and the difference of the tips, S0 x with S0 = eq. 6-4; the shaped-locked
// controller builds its errors and sliding variables on S0 (integrable, and what the
// references mean), and uses the general S where only rates and forces appear (the inertias
// and coupling here, the analysis in docs/control.md). Both share T_L = F1 + F2 and v_E.
#pragma once

#include <Eigen/LU>

#include "softgrip/core/types.hpp"

namespace softgrip {

using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;

/// The decomposition at one instant: the tips' task inertias and everything built from them.
struct PassiveDecomposition {
  Mat2 M1 = Mat2::Identity(), M2 = Mat2::Identity();  ///< tip inertias [kg]
  Mat2 ML = 2.0 * Mat2::Identity();                   ///< locked inertia M1 + M2 [kg]
  Mat2 ME = 0.5 * Mat2::Identity();                   ///< shaped inertia (M1^-1 + M2^-1)^-1 [kg]
  Mat2 A1 = 0.5 * Mat2::Identity(), A2 = 0.5 * Mat2::Identity();  ///< M_L^-1 M1, M_L^-1 M2

  PassiveDecomposition() = default;
  /// M1, M2 symmetric positive definite (not checked: a hot-path type).
  PassiveDecomposition(const Mat2& m1, const Mat2& m2) { update(m1, m2); }

  void update(const Mat2& m1, const Mat2& m2) {
    M1 = m1;
    M2 = m2;
    ML = M1 + M2;
    const Mat2 MLinv = ML.inverse();
    A1 = MLinv * M1;
    A2 = MLinv * M2;
    ME = M1 * A2;                          // M1 M_L^-1 M2
    ME = 0.5 * (ME + ME.transpose()).eval();  // symmetric up to rounding; keep it exactly so
  }

  /// S (4 x 4): [v_L; v_E] = S [v1; v2].
  Mat4 S() const {
    Mat4 s;
    s << A1, A2, Mat2::Identity(), -Mat2::Identity();
    return s;
  }
  /// S^-1: [v1; v2] = S^-1 [v_L; v_E].
  Mat4 Sinv() const {
    Mat4 s;
    s << Mat2::Identity(), A2, Mat2::Identity(), -A1;
    return s;
  }
  /// The decomposed inertia S^-T diag(M1, M2) S^-1 = diag(M_L, M_E) (4 x 4).
  Mat4 decomposedInertia() const {
    Mat4 m = Mat4::Zero();
    m.topLeftCorner<2, 2>() = ML;
    m.bottomRightCorner<2, 2>() = ME;
    return m;
  }

  Vec2 lockedVelocity(const Vec2& v1, const Vec2& v2) const { return A1 * v1 + A2 * v2; }
  static Vec2 shapedVelocity(const Vec2& v1, const Vec2& v2) { return v1 - v2; }
  /// Tip forces from locked and shaped forces: F_tips = S^T [T_L; T_E].
  void tipForces(const Vec2& TL, const Vec2& TE, Vec2& F1, Vec2& F2) const {
    F1 = A1.transpose() * TL + TE;
    F2 = A2.transpose() * TL - TE;
  }
  /// Locked and shaped forces from tip forces: [T_L; T_E] = S^-T F_tips.
  void splitForces(const Vec2& F1, const Vec2& F2, Vec2& TL, Vec2& TE) const {
    TL = F1 + F2;
    TE = A2.transpose() * F1 - A1.transpose() * F2;
  }

  /// The coupling (Coriolis) terms of eqs. 6-1, 6-2: with the tips' task dynamics
  /// M_i dv_i + C_i v_i = F_i and the inertias' rates dM_i, the decomposed system
  /// diag(M_L, M_E) d[v_L; v_E] + Cbar [v_L; v_E] = [T_L; T_E] has
  /// Cbar = S^-T (diag(M1, M2) d(S^-1)/dt + diag(C1, C2) S^-1) = [C_L, C_LE; C_EL, C_E].
  /// d(S^-1)/dt needs dA_i = M_L^-1 (dM_i - dM_L A_i).
  Mat4 coupling(const Mat2& dM1, const Mat2& dM2, const Mat2& C1, const Mat2& C2) const {
    const Mat2 MLinv = ML.inverse();
    const Mat2 dML = dM1 + dM2;
    const Mat2 dA1 = MLinv * (dM1 - dML * A1), dA2 = MLinv * (dM2 - dML * A2);
    Mat4 dSinv = Mat4::Zero();
    dSinv.topRightCorner<2, 2>() = dA2;
    dSinv.bottomRightCorner<2, 2>() = -dA1;
    Mat4 Mt = Mat4::Zero(), Ct = Mat4::Zero();
    Mt.topLeftCorner<2, 2>() = M1;
    Mt.bottomRightCorner<2, 2>() = M2;
    Ct.topLeftCorner<2, 2>() = C1;
    Ct.bottomRightCorner<2, 2>() = C2;
    const Mat4 Si = Sinv();
    return Si.transpose() * (Mt * dSinv + Ct * Si);
  }
};

/// The thesis's S of eq. 6-4: midpoint and difference (the equal-inertia decomposition).
inline Mat4 midpointDifferenceS() {
  Mat4 s;
  s << 0.5 * Mat2::Identity(), 0.5 * Mat2::Identity(), Mat2::Identity(), -Mat2::Identity();
  return s;
}

/// Task-space inertia of a tip: J^-T M_q J^-1 (J 2 x 2, invertible) [kg].
inline Mat2 tipInertia(const Mat2& Mq, const Mat2& J) {
  const Mat2 Jinv = J.inverse();
  Mat2 m = Jinv.transpose() * Mq * Jinv;
  return 0.5 * (m + m.transpose());
}

}  // namespace softgrip
