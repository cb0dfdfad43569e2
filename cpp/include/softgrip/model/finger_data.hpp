// FingerDataT: every buffer the model algorithms write. Sized once for a model, then reused:
// no algorithm allocates. Any number of Data may serve one Model (threads, sweeps).
#pragma once

#include <Eigen/Cholesky>

#include "softgrip/model/finger_model.hpp"
#include "softgrip/model/pcc_functions.hpp"

namespace softgrip {

template <int N>
struct FingerDataT {
  // --- kinematics (computeKinematics) ---------------------------------------------------
  Vec<N> phi_base;    ///< angle of each segment's base frame, sum_{j<i} q_j [rad]
  Mat2N<N> seg_tip;   ///< chord of each segment, base-frame axes: R(phi_{i-1}) L_i (cosc, sinc) [m]
  Mat2N<N> seg_tip_d1, seg_tip_d2;  ///< its first/second derivative w.r.t. q_i
  Mat2N<N> seg_com, seg_com_d1, seg_com_d2;  ///< the same for the centre of mass of the arc
  Mat2N<N> base;      ///< base point of each segment [m]
  Mat2N<N> com;       ///< centre of mass of each segment [m]
  Vec2 tip = Vec2::Zero();  ///< fingertip [m]
  double tip_angle = 0.0;   ///< fingertip frame angle, from +y towards +x [rad]
  Mat2N<N> J_tip;           ///< d tip / d q [m/rad]
  MatStack<N> J_com;        ///< d com_i / d q stacked, rows 2i..2i+1 [m/rad]
  // --- velocity terms (computeKinematicsDerivatives) ----------------------------------
  Mat2N<N> dJ_tip;          ///< d/dt J_tip [m/(rad s)]
  MatStack<N> dJ_com;       ///< d/dt J_com stacked
  // --- dynamics (computeDynamics) ----------------------------------------------------
  Mat<N> M;   ///< mass matrix [kg m^2]
  Mat<N> C;   ///< Coriolis/centrifugal matrix, M' - 2C skew-symmetric [kg m^2/s]
  Vec<N> G;   ///< gravity torque [N m]
  Vec<N> tau, rhs, ddq;  ///< scratch of forwardDynamics
  Eigen::LLT<Mat<N>> llt;
  // --- regressor ------------------------------------------------------------------------
  RegressorMat<N> Y;  ///< dynamic regressor, n x 3n

  FingerDataT() = default;
  explicit FingerDataT(const FingerModelT<N>& model) { resize(model.n()); }

  void resize(int n) {
    phi_base.setZero(n);
    seg_tip.setZero(2, n); seg_tip_d1.setZero(2, n); seg_tip_d2.setZero(2, n);
    seg_com.setZero(2, n); seg_com_d1.setZero(2, n); seg_com_d2.setZero(2, n);
    base.setZero(2, n); com.setZero(2, n);
    J_tip.setZero(2, n); dJ_tip.setZero(2, n);
    J_com.setZero(2 * n, n); dJ_com.setZero(2 * n, n);
    M.setZero(n, n); C.setZero(n, n); G.setZero(n);
    tau.setZero(n); rhs.setZero(n); ddq.setZero(n);
    if constexpr (N == Dynamic) llt = Eigen::LLT<Mat<N>>(n);  // fixed size: nothing to size
    Y.setZero(n, 3 * n);
  }
};

using FingerData = FingerDataT<Dynamic>;
using FingerData2 = FingerDataT<2>;

}  // namespace softgrip
