// Adaptive Jacobian fingertip controller (thesis chapter 6, eqs. 5-15 to 5-17, after Cheah,
// Liu and Slotine 2006): tracks a fingertip path x_d(t) while it learns the finger's
// effective segment lengths L (the kinematics, which a tip load bends away from PCC), its
// dynamic parameters theta_d = [masses, K, D] and its pressure-to-torque gains alpha.
// Derivation and the singularity rule: docs/control.md, "Cartesian control".
//
//   x      tip estimate: the camera's tip carried to now (TipEstimatorT), e = x - x_d
//   J_hat  = d(Y_k(q) L_hat)/dq,   dx_hat = J_hat dq,   de = dx_hat - dx_d
//   dx_r   = dx_d - lambda e,      dq_r = J_hat^+ dx_r,   ddq_r = J_hat^+ (ddx_r - dJ_hat dq_r)
//   s      = dq - dq_r
//   F      = Kv de + Kp e                                   (task-space "force" [N])
//   tau    = Y_d(q, dq, dq_r, ddq_r) theta_hat - J_hat^T F - J_hat^T f_hat        (5-15)
//   p      = clip(tau ./ alpha_hat, 0, p_max)   (with valve_lag: the valve gets p through the
//            lead (1 + T_v s) / (1 + T_d s)^2 of pressure_loop.hpp; the laws learn from p)
//   theta_hat' = -Ld Y_d^T s                                               (5-16)
//   L_hat'     =  Lk [Y_J(q, dq)^T (Kp + lambda Kv) e + gamma_p Y_k(q_c)^T eps]  (5-17, below)
//   alpha_hat' =  La p .* s
//   f_hat'     =  P^-1 J_hat s          (the external tip force, as the joint controller's 4-8)
//   d_hat'     = -Gamma s               (a constant joint torque the model misses; tau += d_hat)
// With V = 1/2 s^T M s + 1/2 (Kp + lambda Kv) |e|^2 + 1/2 |Dtheta|^2_{Ld^-1}
//          + 1/2 |DL|^2_{Lk^-1} + 1/2 |Dalpha|^2_{La^-1} + 1/2 |f - f_hat|^2_P
//          + 1/2 |d - d_hat|^2_{Gamma^-1}
// these laws give V' = -s^T D s - Kv |de|^2 - lambda Kp |e|^2 <= 0 for a constant tip force f
// (plus s^T (J - J_hat)^T f, which vanishes as the lengths converge). The task velocity is the
// estimated one, J_hat dq (a 60 Hz camera with 25 ms latency cannot be differentiated), and
// then the kinematic law must see the position error only: eq. 5-17 as printed, with
// (Kv de + Kp e), is the same law when the true task velocity is measured.
// eps = x_cam - Y_k(q_c) L_hat is the camera's prediction error: the last camera tip against
// the estimated kinematics at the angles q_c of its capture time (composite adaptation, after
// Slotine and Li). It adds -gamma_p |Y_k(q_c) DL|^2 to V' (when the finger is a PCC finger
// with lengths L), and it is what makes Y_k(q) L_hat converge to the measured tip: the
// tracking term alone only asks for a Jacobian good enough to track, because the tip it
// tracks is the camera's. gamma_p = 0 (the thesis preset) is eq. 5-17 alone.
// J_hat^+ is the damped least-squares inverse J^T (J J^T + mu^2 I)^-1: the finger is singular
// when every segment is straight (all columns of J point along x), and near there the damping
// bounds dq_r at |dx_r| / (2 mu) instead of letting it grow without bound.
// As in the joint controllers, estimates are projected onto boxes around their initial
// values (lengths, alpha > 0) and every law holds while the command of a segment saturates in
// the direction s asks for.
#pragma once

#include <Eigen/LU>  // Mat2::inverse
#include <limits>

#include "softgrip/control/controller.hpp"
#include "softgrip/control/pressure_allocation.hpp"
#include "softgrip/control/pressure_loop.hpp"
#include "softgrip/control/tip_estimator.hpp"
#include "softgrip/control/tip_load_observer.hpp"
#include "softgrip/control/velocity_filter.hpp"
#include "softgrip/model/regressor.hpp"

namespace softgrip {

/// Gains and settings. The defaults are scaled to the thesis finger: through J (~0.1 m/rad)
/// the task-space Kp and Kv act on the bending angles like the joint controller's Table 4.1
/// gains (J^T Kp J ~ 0.02 N m/rad, J^T Kv J ~ 0.003 N m s/rad). Table 5.1 as printed
/// (cartesianThesisGains(): Kp 50 N/m, Kv 10 N s/m) is 25-30x stiffer: read in SI, its
/// damping J^T Kv J / M has a time constant of about one 1 ms period, and the discrete law
/// chatters and loses the path on this finger (docs/control.md). Vectors of size 1 apply to all.
struct CartesianAdaptiveGains {
  double Kp = 2.0;        ///< [N/m]
  double Kv = 0.3;        ///< [N s/m]
  /// [1/s]: dx_r = dx_d - lambda e (the "alpha" of Table 5.1, 3 there; 5 with the force
  /// estimate: the estimate's integral gain is force_gain * lambda)
  double lambda = 5.0;
  Eigen::VectorXd Ld = Eigen::VectorXd::Constant(1, 0.01);  ///< 1 or 3n (masses, K, D)
  /// Length adaptation gain [m^2/(J s)... L_hat' [m/s] = Lk Y_J^T (Kp + lambda Kv) e], 1 or n.
  Eigen::VectorXd Lk = Eigen::VectorXd::Constant(1, 1.0);
  double prediction_gain = 2.0;  ///< gamma_p [N/m] of the camera prediction term (0: none)
  Eigen::VectorXd La = Eigen::VectorXd::Constant(1, 0.0);   ///< alpha gain, 1 or n (0: alpha fixed)
  double singularity_damping = 0.005;  ///< mu [m] of the damped inverse
  double length_min_factor = 0.5, length_max_factor = 2.0;  ///< projection of L_hat
  double alpha_min_factor = 0.3, alpha_max_factor = 3.0;    ///< projection of alpha_hat
  double theta_max_factor = 5.0;  ///< theta_hat in [0, factor * theta_hat(0)]
  double tip_dead_zone = 0.0;     ///< [m]: the length law sees e shrunk by this (noise)
  /// External tip force adaptation P^-1 [N/m] (f_hat' [N/s] = P^-1 J_hat s [m/s]), 1 or 2
  /// entries; 0: no force estimate (eq. 5-15 as printed). At rest J_hat s = lambda e, so it
  /// acts as an integral term of gain P^-1 lambda on the tip error, and through J_hat s's de
  /// part as P^-1 more task stiffness: on chapter 6's rig the thesis finger diverges from
  /// P^-1 = 5 N/m at lambda = 5 (bench/cartesian_load.py), so the default keeps 2.5x from it.
  Eigen::VectorXd force_gain = Eigen::VectorXd::Constant(1, 2.0);
  double force_limit = 1.0;       ///< |f_hat_x|, |f_hat_y| <= force_limit [N]
  double force_leakage = 0.0;     ///< [1/s]: f_hat' -= force_leakage f_hat (sigma-modification)
  /// Joint torque bias adaptation Gamma [N m/rad] (d_hat' [N m/s] = -Gamma s [rad/s]), 1 or n;
  /// 0: none. The model's error at a pose is a joint torque; lifted through J_hat^T a tip
  /// force reaches it only as |J_hat|^2, and the finger's weak direction (the smaller
  /// singular value of J, ~14 mm on the thesis finger against ~100 mm) is then left to the
  /// slow parameter laws: a 5 mm step along it took 1.3-1.6 s (docs/control.md, "The 5 mm step").
  Eigen::VectorXd torque_gain = Eigen::VectorXd::Constant(1, 0.0);
  double torque_limit = 0.05;     ///< |d_hat_i| <= torque_limit [N m]
  /// Lengths and the tip load from the camera (TipLoadObserverT, docs/control.md "Load
  /// rejection"): L_hat is the observer's (the length law above is off), the observed force
  /// f_obs is cancelled through J_hat^T beside f_hat, and the tip is the camera carried to
  /// now by the deflected kinematics. false: the gradient length law (eq. 5-17 + prediction).
  bool load_observer = true;
  TipLoadObserverSettings observer;  ///< its compliance (identify-compliance) and noise model
  /// [s] the flex chain's delay: a camera sample captured at t_c is matched to the angles read
  /// at t_c + angle_lag (a first-order low-pass at f_c delays by 1/(2 pi f_c)); observer only.
  double angle_lag = 0.0;
  /// [s] time constant of the camera's residual x_cam - x_capture (TipEstimatorT): the
  /// camera's frame-to-frame noise is averaged over it, the model's error is followed at its
  /// rate; 0: each frame's residual as it is.
  double camera_residual_time = 0.0;
  /// Valve lag T_v per chamber [s], 1 or n (0: none). With T_v > pressure_loop_time the
  /// wanted pressure p goes through the lead (1 + T_v s) / (1 + T_d s)^2 (pressure_loop.hpp,
  /// Lead mode) before the valve, so that a first-order valve of lag T_v applies p lagged by
  /// 2 T_d instead of T_v: the laws above assume the torque they command is applied at once.
  Eigen::VectorXd valve_lag = Eigen::VectorXd::Zero(1);
  double pressure_loop_time = 0.005;  ///< T_d [s] of the lead
  double velocity_cutoff_hz = 20.0;
  double p_max = 2.0;             ///< [bar]
  double rate_limit = std::numeric_limits<double>::infinity();  ///< [bar/s], as the rig's
};

/// Table 5.1: Kp 50, Kv 10, Ld 0.01, Lk 1.6, alpha (lambda) 3; alpha_hat fixed.
CartesianAdaptiveGains cartesianThesisGains();

template <int N>
class CartesianAdaptiveControllerT final : public TipControllerT<N> {
 public:
  /// estimate: the controller's model: its lengths are L_hat(0), its masses, K, D are
  /// theta_hat(0) and its alpha is alpha_hat(0). The dynamic regressor uses the estimate's
  /// lengths throughout (a fixed, known function, as the analysis needs).
  /// @throw std::invalid_argument on a gain of the wrong size or sign.
  CartesianAdaptiveControllerT(const FingerModelT<N>& estimate,
                               const CartesianAdaptiveGains& gains = CartesianAdaptiveGains());

  void reset(const MeasurementT<N>& m) override;
  const Vec<N>& step(double dt, const MeasurementT<N>& m, const TipReference& r) override;
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return "cartesian_adaptive"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return model_.n(); }
  /// Angles and the tip (a camera, or the ideal rig's exact tip).
  unsigned reads() const override { return kSignalAngles | kSignalTip; }

  const Vec<N>& lengthHat() const { return L_hat_; }        ///< L_hat [m]
  const ThetaVec<N>& thetaHat() const { return theta_hat_; }  ///< [masses, K, D]
  const Vec<N>& alphaHat() const { return alpha_hat_; }     ///< [N m/bar]
  const Vec2& forceHat() const { return f_hat_; }           ///< f_hat [N], base frame
  const Vec<N>& torqueHat() const { return d_hat_; }        ///< d_hat [N m], per segment
  /// The observed tip load f_obs [N] (0 without the load observer or a camera).
  const Vec2& observedForce() const { return f_obs_; }
  /// True while the tip is the kinematics alone (no camera sample yet): curvature only.
  bool curvatureOnly() const { return !tips_.hasCamera(); }
  const Vec2& tipEstimate() const { return tips_.tip(); }   ///< x [m]
  /// The Lyapunov function above for a known truth [J] (analysis and tests): true model, state
  /// (q, dq), reference r, the true tip of the truth's PCC kinematics and the true constant
  /// tip force f_true [N] (its term only when the force is estimated).
  double lyapunov(const FingerModelT<N>& truth, const Vec<N>& q, const Vec<N>& dq,
                  const TipReference& r, const Vec2& f_true = Vec2::Zero()) const;

 private:
  void publishSignals();
  const Vec2& estimateTip(const MeasurementT<N>& m);
  void adaptLengths(double dt, const Vec<N>& dq, bool any_blocked);

  FingerModelT<N> model_;      // dynamics: the estimate's lengths, theta_hat in the regressor
  FingerModelT<N> kin_;        // kinematics: lengths L_hat
  mutable FingerDataT<N> data_, kin_data_;
  double Kp_, Kv_, lambda_, mu_, dead_zone_, gamma_p_ = 0.0, force_limit_ = 0.0, force_leakage_ = 0.0;
  Vec2 Lf_ = Vec2::Zero(), f_hat_ = Vec2::Zero();
  ThetaVec<N> Ld_, theta0_, theta_max_, theta_hat_, ytheta_;
  Vec<N> Lk_, L0_, L_hat_, L_min_, L_max_;
  Vec<N> La_, alpha0_, alpha_hat_, alpha_min_, alpha_max_;
  Vec<N> Gd_, d_hat_;
  double torque_limit_ = 0.0;
  PressureAllocationT<N> alloc_;
  PressureLoopT<N> loop_;  // the valve-lag lead (off at valve_lag 0)
  VelocityFilterT<N> filter_;
  TipEstimatorT<N> tips_;
  bool use_observer_ = false;
  TipLoadObserverT<N> observer_;
  Vec2 f_obs_ = Vec2::Zero(), x_cap_ = Vec2::Zero(), v_tip_ = Vec2::Zero();
  Vec<N> dqr_, ddqr_, s_, s_eff_, tau_, tmp_;
  Mat2N<N> YJ_;
  Vec2 e_ = Vec2::Zero(), de_ = Vec2::Zero(), F_ = Vec2::Zero(), x_kin_ = Vec2::Zero();
  ControllerFault fault_ = ControllerFault::Ok;
  SignalSet signals_;
};

using CartesianAdaptiveController2 = CartesianAdaptiveControllerT<2>;
using CartesianAdaptiveController = CartesianAdaptiveControllerT<Dynamic>;
extern template class CartesianAdaptiveControllerT<2>;
extern template class CartesianAdaptiveControllerT<Dynamic>;

/// Damped least-squares inverse applied to a vector: J^T (J J^T + mu^2 I)^-1 v (2 x n J).
template <int N>
void dampedInverseApply(const Mat2N<N>& J, double mu, const Vec2& v, Vec<N>& out) {
  const Mat2 A = J * J.transpose() + mu * mu * Mat2::Identity();
  const Vec2 w = A.inverse() * v;  // 2 x 2 first: no n x 2 temporary
  out.noalias() = J.transpose() * w;
}

}  // namespace softgrip
