// Dynamics of the PCC finger (thesis section 4.2, eqs. 3-17 to 3-19; docs/conventions.md section 4).
//
// Della Santina's augmented formulation matches each segment with an RPPR rigid chain whose
// only mass is a point mass mu_i at the centre of mass of the arc. For point masses eq. (3-18)
// reduces to
//   M(q)     =  sum_i mu_i Jc_i^T Jc_i
//   C(q, dq) =  sum_i mu_i Jc_i^T dJc_i          (so M' - 2C is skew-symmetric)
//   G(q)     = -sum_i mu_i Jc_i^T g
// and the equation of motion (3-19) is
//   M ddq + (C + D) dq + G + K q = alpha .* p + J_tip^T f_ext.
#pragma once

#include "softgrip/model/kinematics.hpp"

namespace softgrip {

/// Kinematics, their derivatives and M, C, G at (q [rad], dq [rad/s]).
/// Writes everything computeKinematics(Derivatives) writes, and data.M, data.C, data.G.
template <int N>
void computeDynamics(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
                     const Vec<N>& dq);

/// ddq [rad/s^2] from the state, chamber pressures p [bar] and a tip force f_ext [N] in the
/// base frame (eq. 3-19 solved for ddq). Writes what computeDynamics writes, data.tau, data.ddq.
template <int N>
const Vec<N>& forwardDynamics(const FingerModelT<N>& model, FingerDataT<N>& data,
                              const Vec<N>& q, const Vec<N>& dq, const Vec<N>& p,
                              const Vec2& f_ext = Vec2::Zero());

/// The same, with the tip force a function of the tip state: force(tip [m], tip velocity
/// [m/s]) -> Vec2 [N]. Contact models plug in here so that the integrator (ROS2 or RK4) sees them at every stage.
template <int N, class TipForce>
const Vec<N>& forwardDynamicsWithForce(const FingerModelT<N>& model, FingerDataT<N>& data,
                                       const Vec<N>& q, const Vec<N>& dq, const Vec<N>& p,
                                       TipForce&& force);

/// Generalised force [N m] that produces ddq: M ddq + (C + D) dq + G + K q (no pressure).
template <int N>
Vec<N> inverseDynamics(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
                       const Vec<N>& dq, const Vec<N>& ddq);

/// Mechanical energy [J]: kinetic 1/2 dq^T M dq, gravity -sum mu_i g.com_i, elastic 1/2 q^T K q.
struct Energy {
  double kinetic = 0.0, gravity = 0.0, elastic = 0.0;
  double total() const { return kinetic + gravity + elastic; }
};
template <int N>
Energy energy(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
              const Vec<N>& dq);

// ---- implementation -------------------------------------------------------------------

template <int N>
void computeDynamics(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
                     const Vec<N>& dq) {
  computeKinematics(model, data, q);
  computeKinematicsDerivatives(model, data, dq);
  const int n = model.n();
  data.M.setZero();
  data.C.setZero();
  data.G.setZero();
  if constexpr (N == Dynamic) {
    // Segment i's centre of mass moves with q_0..q_i only: its Jacobian's columns beyond i
    // are 0, so its term fills the leading (i+1) x (i+1) block. Coefficient-wise products
    // (lazyProduct): a depth of 2 is too shallow for Eigen's blocked product to pay.
    for (int i = 0; i < n; ++i) {
      const int c = i + 1;
      const auto Jc = data.J_com.block(2 * i, 0, 2, c);
      const auto dJc = data.dJ_com.block(2 * i, 0, 2, c);
      const double mu = model.mass[i];
      data.M.topLeftCorner(c, c).noalias() += mu * Jc.transpose().lazyProduct(Jc);
      data.C.topLeftCorner(c, c).noalias() += mu * Jc.transpose().lazyProduct(dJc);
      data.G.head(c).noalias() -= mu * Jc.transpose() * model.gravity;
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const auto Jc = data.J_com.template block<2, N>(2 * i, 0, 2, n);
      const auto dJc = data.dJ_com.template block<2, N>(2 * i, 0, 2, n);
      const double mu = model.mass[i];
      data.M.noalias() += mu * Jc.transpose() * Jc;
      data.C.noalias() += mu * Jc.transpose() * dJc;
      data.G.noalias() -= mu * Jc.transpose() * model.gravity;
    }
  }
}

namespace detail {
template <int N>
const Vec<N>& solveAcceleration(const FingerModelT<N>& model, FingerDataT<N>& data,
                                const Vec<N>& q, const Vec<N>& dq, const Vec<N>& p,
                                const Vec2& f_ext) {
  data.tau = model.alpha.cwiseProduct(p);
  data.tau.noalias() += data.J_tip.transpose() * f_ext;
  data.rhs = data.tau - data.G - model.stiffness.cwiseProduct(q) - model.damping.cwiseProduct(dq);
  data.rhs.noalias() -= data.C * dq;
  data.llt.compute(data.M);
  data.ddq = data.llt.solve(data.rhs);
  return data.ddq;
}
}  // namespace detail

template <int N>
const Vec<N>& forwardDynamics(const FingerModelT<N>& model, FingerDataT<N>& data,
                              const Vec<N>& q, const Vec<N>& dq, const Vec<N>& p,
                              const Vec2& f_ext) {
  computeDynamics(model, data, q, dq);
  return detail::solveAcceleration(model, data, q, dq, p, f_ext);
}

template <int N, class TipForce>
const Vec<N>& forwardDynamicsWithForce(const FingerModelT<N>& model, FingerDataT<N>& data,
                                       const Vec<N>& q, const Vec<N>& dq, const Vec<N>& p,
                                       TipForce&& force) {
  computeDynamics(model, data, q, dq);
  const Vec2 v_tip = data.J_tip * dq;
  const Vec2 f = force(data.tip, v_tip);
  return detail::solveAcceleration(model, data, q, dq, p, f);
}

template <int N>
Vec<N> inverseDynamics(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
                       const Vec<N>& dq, const Vec<N>& ddq) {
  computeDynamics(model, data, q, dq);
  Vec<N> tau = data.M * ddq + data.C * dq + data.G;
  tau += model.damping.cwiseProduct(dq) + model.stiffness.cwiseProduct(q);
  return tau;
}

template <int N>
Energy energy(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
              const Vec<N>& dq) {
  computeKinematics(model, data, q);
  Energy e;
  for (int i = 0; i < model.n(); ++i) {
    const auto Jc = data.J_com.template block<2, N>(2 * i, 0, 2, model.n());
    const Vec2 v = Jc * dq;
    e.kinetic += 0.5 * model.mass[i] * v.squaredNorm();
    e.gravity -= model.mass[i] * model.gravity.dot(data.com.col(i));
  }
  e.elastic = 0.5 * q.dot(model.stiffness.cwiseProduct(q));
  return e;
}

}  // namespace softgrip
