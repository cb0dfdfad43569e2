// PCC kinematics of an n-segment finger (thesis section 4.1; docs/conventions.md section 3).
//
// Segment i (0-based here, 1-based in the thesis) with length L_i and bending angle q_i has,
// in its own base frame, the centre line p(s) = (L/q)(1 - cos(q s/L), sin(q s/L)). Frames chain
// with phi_i = q_0 + ... + q_{i-1} and R(phi) = [[cos, sin], [-sin, cos]] (angles from +y
// towards +x). Eq. (3-3) as printed does not chain into one smooth curve; this is the
// consistent form (tested against the integrated centre line).
#pragma once

#include "softgrip/model/finger_data.hpp"

namespace softgrip {

/// R(phi): rotation of a vector by phi from +y towards +x.
inline Mat2 rotation(double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  Mat2 R;
  R << c, s, -s, c;
  return R;
}

/// R(phi + q) from R(phi) and a segment's functions of q: R(phi) R(q), with the sin and cos of
/// q that pccFunctions already took (a frame chained this way costs no sin or cos of its own;
/// it agrees with rotation(phi + q) to a few ulp per segment).
inline Mat2 turned(const Mat2& R, const PccFunctions& f) {
  Mat2 Rq;
  Rq << f.cos_q, f.sin_q, -f.sin_q, f.cos_q;
  return R * Rq;
}

/// Positions and Jacobians at configuration q [rad], shape (n).
/// Writes data.phi_base, seg_*, base, com, tip, tip_angle, J_tip, J_com.
template <int N>
void computeKinematics(const FingerModelT<N>& model, FingerDataT<N>& data,
                       const Vec<N>& q);

/// Time derivatives of the Jacobians at (q, dq) [rad, rad/s]; requires computeKinematics(q)
/// first (it uses the second derivatives stored there). Writes data.dJ_tip and data.dJ_com.
template <int N>
void computeKinematicsDerivatives(const FingerModelT<N>& model, FingerDataT<N>& data,
                                  const Vec<N>& dq);

/// Kinematic regressor Y_k(q), 2 x n: tip = Y_k(q) * L, linear in the lengths (chapter 6).
template <int N>
Mat2N<N> kinematicRegressor(const Vec<N>& q);

/// Y_k(q) written into Y (sized 2 x n by the caller: no allocation).
template <int N>
void kinematicRegressorInto(const Vec<N>& q, Mat2N<N>& Y);

/// Y_k(q) * L without forming Y_k: the PCC tip [m] for bending angles q and lengths L (no
/// allocation, for any N).
template <int N>
Vec2 tipFromLengths(const Vec<N>& q, const Vec<N>& L);

/// Velocity regressor Y_J(q, dq), 2 x n: d(tip)/dt = J(q, L) dq = Y_J(q, dq) * L, linear in
/// the lengths (the adaptive Jacobian law of chapter 6 adapts L through it). Column j is
/// d/dt of Y_k's column j: dphi_j E y_j + dq_j R(phi_j) (cosc', sinc')(q_j). Writes into Y
/// (sized 2 x n by the caller: no allocation).
template <int N>
void velocityRegressor(const Vec<N>& q, const Vec<N>& dq, Mat2N<N>& Y);

/// Point at arc length fraction u in [0, 1] of segment i (0-based) after computeKinematics.
template <int N>
Vec2 centreLinePoint(const FingerModelT<N>& model, const FingerDataT<N>& data,
                     const Vec<N>& q, int segment, double u);

}  // namespace softgrip

#include "softgrip/model/kinematics.hxx"
