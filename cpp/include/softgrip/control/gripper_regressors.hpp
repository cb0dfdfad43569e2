// The regressors of the shaped-locked gripper controller (thesis chapter 7, eqs. 6-24 to
// 6-37), in the gripper frame (model/gripper_frame.hpp: finger 1, index 0, mirrored). The
// stacked kinematic parameters are the four segment lengths
// L = (L_11, L_12, L_21, L_22) (finger, segment), the stacked dynamic parameters the two
// fingers' theta_d = [masses, K, D] (6 each, 12 in all).
//
// Kinematics. Finger i's tip is x_i = b_i + R_i Y_k(q_i) L_i (R_0 = diag(-1, 1), R_1 = I), so
// the midpoint X_L = (x1 + x2)/2 and the difference X_E = x1 - x2 are affine in L:
//   X_L = Y_L(q) L + (b_1 + b_2)/2,   Y_L = 1/2 [R_0 Y_k(q_1), R_1 Y_k(q_2)]
//   X_E = Y_E(q) L + (b_1 - b_2),     Y_E =     [R_0 Y_k(q_1), -R_1 Y_k(q_2)]
// and their rates are linear in L through the velocity regressor Y_J(q, dq) (dx = J dq = Y_J L):
//   dX_L = Y_Lk L,  Y_Lk = 1/2 [R_0 Y_J(q_1, dq_1), R_1 Y_J(q_2, dq_2)],
//   dX_E = Y_Ek L,  Y_Ek =     [R_0 Y_J(q_1, dq_1), -R_1 Y_J(q_2, dq_2)].
// Y_Lk is the thesis's kinematic regressor of eq. 6-25.
//
// Dynamics. Finger i's joint dynamics are Y_d,i(q_i, dq_i, dq_r,i, ddq_r,i) theta_i (model/
// regressor.hpp). Through the tip Jacobian J_i (gripper frame, square) the tip force that
// produces that torque is W_i theta_i with W_i = J_i^-T Y_d,i (2 x 6). The locked and shaped
// forces are S0^-T of the tip forces (S0 = eq. 6-4, S0^-T = [I, I; I/2, -I/2]):
//   Y_Lr = [W_1, W_2],   Y_Er = [W_1 / 2, -W_2 / 2]    (2 x 12 each)
// so Y_Lr theta = F1 + F2 (the locked force), Y_Er theta = (F1 - F2)/2 (the shaped force
// conjugate to X_E under S0: F_tips . v_tips = T_L . dX_L + T_E . dX_E).
#pragma once

#include "softgrip/model/gripper_frame.hpp"
#include "softgrip/model/kinematics.hpp"

namespace softgrip {

using Mat24 = Eigen::Matrix<double, 2, 4>;
using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat212 = Eigen::Matrix<double, 2, 12>;

/// R_i applied to the rows of a finger-frame 2 x 2 block (finger 1 mirrored).
inline Mat2 mirrorRows(int finger, const Mat2& local) {
  Mat2 out = local;
  out.row(0) *= GripperFrame::mirrorSign(finger);
  return out;
}

/// Y_L, Y_E of the midpoint and difference positions and the constant parts c_L, c_E:
/// X_L = Y_L L + c_L, X_E = Y_E L + c_E. q stacked (finger 1 seg 1, seg 2, finger 2 ...).
inline void lockedShapedPositionRegressors(const GripperFrame& frame, const Eigen::Vector4d& q,
                                           Mat24& YL, Mat24& YE, Vec2& cL, Vec2& cE) {
  Mat2N<2> Y1, Y2;
  kinematicRegressorInto<2>(q.head<2>(), Y1);
  kinematicRegressorInto<2>(q.tail<2>(), Y2);
  const Mat2 R1 = mirrorRows(0, Y1), R2 = mirrorRows(1, Y2);
  YL << 0.5 * R1, 0.5 * R2;
  YE << R1, -R2;
  cL = 0.5 * (frame.base(0) + frame.base(1));
  cE = frame.base(0) - frame.base(1);
}

/// Y_Lk, Y_Ek: dX_L = Y_Lk L, dX_E = Y_Ek L (q, dq stacked) [m/s per m].
inline void lockedShapedVelocityRegressors(const Eigen::Vector4d& q, const Eigen::Vector4d& dq,
                                           Mat24& YLk, Mat24& YEk) {
  Mat2N<2> Y1, Y2;
  velocityRegressor<2>(q.head<2>(), dq.head<2>(), Y1);
  velocityRegressor<2>(q.tail<2>(), dq.tail<2>(), Y2);
  const Mat2 R1 = mirrorRows(0, Y1), R2 = mirrorRows(1, Y2);
  YLk << 0.5 * R1, 0.5 * R2;
  YEk << R1, -R2;
}

/// Y_Lr = [W1, W2] and Y_Er = [W1/2, -W2/2] from the fingers' tip-force regressors
/// W_i = J_i^-T Y_d,i (gripper frame) [N per unit parameter].
inline void lockedShapedDynamicRegressors(const Mat26& W1, const Mat26& W2, Mat212& YLr, Mat212& YEr) {
  YLr << W1, W2;
  YEr << 0.5 * W1, -0.5 * W2;
}

}  // namespace softgrip
