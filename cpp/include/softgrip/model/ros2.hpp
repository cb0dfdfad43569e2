// Linearly implicit two-stage Rosenbrock W-method ROS2 (Verwer, Spee, Blom & Hundsdorfer,
// SIAM J. Sci. Comput. 20(4), 1999) for the finger state x = (q, dq), inputs held over the step.
//
// Why: the point-mass PCC model is stiff (stability.hpp): its fast damped mode needs ~20 RK4
// sub-steps per millisecond for the thesis finger and ~1e4 for a 4-segment one. ROS2 is
// second order for *any* matrix A in W = I - gamma h A (a W-method), and L-stable when A is
// the Jacobian. We take A from the stiff linear part only,
//   A = [[0, I], [-M^-1 K_eff, -M^-1 D_eff]],  K_eff = K + J^T K_tip J,  D_eff = D + J^T C_tip J
// (K_tip, C_tip: 2x2 stiffness and damping of a tip contact, e.g. k n n^T for a penalty wall
// with normal n, zero when not in contact), so a step costs two dynamics
// evaluations and one n x n Cholesky of the SPD matrix S = M + gamma h D_eff + (gamma h)^2 K_eff:
//   W k = f  <=>  S k_v = M f_v - gamma h K_eff f_q,  k_q = f_q + gamma h k_v.
// The scheme: k1 = W^-1 f(x), k2 = W^-1 (f(x + h k1) - 2 k1), x+ = x + h (3/2 k1 + 1/2 k2).
#pragma once

#include <algorithm>
#include <cmath>

#include "softgrip/model/rk4.hpp"

namespace softgrip {

// ---- the step rule: how long a ROS2 step may be (docs/model.md, docs/virtual_rig.md) -------
/// Longest automatic ROS2 step [s] for the finger in free motion: 1 ms, where its error on the
/// thesis validation protocol is < 5e-4 rad (simulateOpenLoop's default, docs/model.md).
constexpr double kRos2MaxStepFree = 1e-3;
/// Longest automatic ROS2 step [s] for a plant whose tip can hit a compliant wall (the
/// virtual rig): through contact on/off events with a 200 N/m wall 1 ms steps are 2.5e-3 rad
/// off the RK4 reference, 0.5 ms steps 7.3e-4 rad (docs/virtual_rig.md).
constexpr double kRos2MaxStepContact = 5e-4;

/// The fewest ROS2 steps of at most max_step [s] that cover dt [s] (at least one). The 1e-9
/// keeps dt an exact multiple of max_step from rounding up to one step more.
inline int ros2Substeps(double dt, double max_step) {
  return std::max(1, static_cast<int>(std::ceil(dt / max_step - 1e-9)));
}

template <int N>
class Ros2T {
 public:
  static constexpr double kGamma = 1.0 + 0.70710678118654752440;  // 1 + 1/sqrt(2)

  Ros2T() = default;
  explicit Ros2T(int n) { resize(n); }
  void resize(int n) {
    for (auto* v : {&fq_, &fv_, &k1q_, &k1v_, &k2q_, &k2v_, &qs_, &dqs_, &rhs_}) v->setZero(n);
    S_.setZero(n, n);
    Keff_.setZero(n, n);
    contact_.setZero(n, n);
    KJ_.setZero(2, n);
    if constexpr (N == Dynamic) llt_ = Eigen::LLT<Mat<N>>(n);
    M_.setZero(n, n);
  }

  /// Advance x by h [s] under pressures p [bar] and the tip force field `force`
  /// (see forwardDynamicsWithForce). tip_stiffness [N/m] and tip_damping [N s/m] are the
  /// 2x2 matrices -d force/d tip and -d force/d tip velocity (base frame); they enter only the
  /// W matrix, so zero is always correct, and the contact's own values keep a stiff contact
  /// stable at large steps.
  template <class TipForce>
  void stepWithForce(const FingerModelT<N>& model, FingerDataT<N>& data, FingerStateT<N>& x,
                     const Vec<N>& p, TipForce&& force, double h,
                     const Mat2& tip_stiffness = Mat2::Zero(),
                     const Mat2& tip_damping = Mat2::Zero()) {
    const double gh = kGamma * h;
    // Stage 1: f(x) and the W matrix at x.
    fv_ = forwardDynamicsWithForce(model, data, x.q, x.dq, p, force);
    fq_ = x.dq;
    M_ = data.M;
    Keff_ = model.stiffness.asDiagonal();
    S_ = M_;
    S_.diagonal() += gh * model.damping + gh * gh * model.stiffness;
    if (!tip_stiffness.isZero(0.0) || !tip_damping.isZero(0.0)) {
      KJ_.noalias() = tip_stiffness * data.J_tip;
      contact_.noalias() = data.J_tip.transpose() * KJ_;  // J^T K_tip J
      Keff_ += contact_;
      S_ += (gh * gh) * contact_;
      KJ_.noalias() = tip_damping * data.J_tip;
      contact_.noalias() = data.J_tip.transpose() * KJ_;  // J^T C_tip J
      S_ += gh * contact_;
    }
    llt_.compute(S_);
    solveW(gh, k1q_, k1v_);
    // Stage 2: f(x + h k1) - 2 k1.
    qs_ = x.q + h * k1q_;
    dqs_ = x.dq + h * k1v_;
    fv_ = forwardDynamicsWithForce(model, data, qs_, dqs_, p, force);
    fq_ = dqs_;
    fv_ -= 2.0 * k1v_;
    fq_ -= 2.0 * k1q_;
    solveW(gh, k2q_, k2v_);
    x.q += h * (1.5 * k1q_ + 0.5 * k2q_);
    x.dq += h * (1.5 * k1v_ + 0.5 * k2v_);
  }

  /// Constant tip force f_ext [N].
  void step(const FingerModelT<N>& model, FingerDataT<N>& data, FingerStateT<N>& x,
            const Vec<N>& p, const Vec2& f_ext, double h) {
    stepWithForce(model, data, x, p, ConstantTipForce{f_ext}, h);
  }

 private:
  // Solve W (kq, kv) = (fq_, fv_) with the factorised S (see the header comment).
  void solveW(double gh, Vec<N>& kq, Vec<N>& kv) {
    rhs_.noalias() = M_ * fv_;
    rhs_.noalias() -= gh * (Keff_ * fq_);
    kv = llt_.solve(rhs_);
    kq = fq_ + gh * kv;
  }

  Vec<N> fq_, fv_, k1q_, k1v_, k2q_, k2v_, qs_, dqs_, rhs_;
  Mat<N> M_, S_, Keff_, contact_;
  Mat2N<N> KJ_;
  Eigen::LLT<Mat<N>> llt_;
};

using Ros2 = Ros2T<Dynamic>;
using Ros22 = Ros2T<2>;

}  // namespace softgrip
