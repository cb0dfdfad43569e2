// Dynamic regressor for adaptive control (thesis eqs. 4-1, 4-6; docs/conventions.md section 4):
//   Y_d(q, dq, dq_r, ddq_r) theta_d = M(q) ddq_r + C(q, dq) dq_r + D dq_r + G(q) + K q
// with theta_d = [mu_1..mu_n, K_1..K_n, D_1..D_n]. Column i (mass mu_i) is
//   Jc_i^T (Jc_i ddq_r + dJc_i(q, dq) dq_r - g),
// column n+i is q_i e_i and column 2n+i is dq_r,i e_i.
#pragma once

#include "softgrip/model/dynamics.hpp"

namespace softgrip {

/// Fills data.Y (n x 3n) and returns it. Units of the result: N m per unit parameter.
/// Computes kinematics and their derivatives at (q, dq) itself.
template <int N>
const RegressorMat<N>& dynamicRegressor(const FingerModelT<N>& model, FingerDataT<N>& data,
                                        const Vec<N>& q, const Vec<N>& dq, const Vec<N>& dq_r,
                                        const Vec<N>& ddq_r) {
  computeKinematics(model, data, q);
  computeKinematicsDerivatives(model, data, dq);
  const int n = model.n();
  data.Y.setZero();
  for (int i = 0; i < n; ++i) {
    const auto Jc = data.J_com.template block<2, N>(2 * i, 0, 2, n);
    const auto dJc = data.dJ_com.template block<2, N>(2 * i, 0, 2, n);
    const Vec2 a = Jc * ddq_r + dJc * dq_r - model.gravity;
    data.Y.col(i).noalias() = Jc.transpose() * a;
    data.Y(i, n + i) = q[i];
    data.Y(i, 2 * n + i) = dq_r[i];
  }
  return data.Y;
}

/// theta_d = [masses, stiffnesses, dampings] of a model.
template <int N>
ThetaVec<N> dynamicParameters(const FingerModelT<N>& model) {
  const int n = model.n();
  ThetaVec<N> th(3 * n);
  th << model.mass, model.stiffness, model.damping;
  return th;
}

}  // namespace softgrip
