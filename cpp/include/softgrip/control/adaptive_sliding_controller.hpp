// Adaptive-sliding bending-angle controller with external-force estimation (thesis section
// 5.1, eqs. 4-2 to 4-9, after Slotine & Li), gains of Table 4.1 as defaults.
//
//   dq_r  = dq_d - Lambda (q - q_d)                       (4-3)
//   s     = dq - dq_r = D_dq + Lambda D_q                 (4-2, 4-14), D_q = q - q_d
//   tau   = Y_d(q, dq, dq_r, ddq_r) theta_hat - Kv D_dq - Kp D_q - J^T F_hat     (4-7)
//   F_hat'     =  P^-1 J s                                (4-8)
//   theta_hat' = -Ld Y_d^T s                              (4-9)
//   p     = clip(tau ./ alpha_hat, 0, p_max)
//
// With the model  M ddq + (C + D) dq + G + K q = tau + J^T F  and the errors
// Dtheta = theta - theta_hat, DF = F - F_hat (the convention of eqs. 4-10/4-12), the
// Lyapunov function (4-11)
//   V = 1/2 s^T M s + 1/2 Dtheta^T Ld^-1 Dtheta + 1/2 D_q^T (Kp + Lambda Kv) D_q
//       + 1/2 DF^T P DF
// has  V' = -D_dq^T Kv D_dq - D_q^T Lambda Kp D_q - s^T D s <= 0  exactly with the printed
// signs of 4-7, 4-8 and 4-9 (docs/control.md derives it). What the thesis does not cover, and
// this implementation adds:
// - projection: theta_hat is kept in a box [theta_min, theta_max] (masses, stiffness,
//   damping >= 0 by default; upper bound a multiple of the initial estimate) and F_hat in
//   |F_hat_j| <= force_limit, so noise cannot drive the estimates away (projection onto a box
//   containing the true parameters never increases V);
// - anti-windup: while segment i is clipped (to [0, p_max], or by the optional slope limit
//   that the rig's supervisor also applies) and s_i asks for more of the clipped direction,
//   s_i is zeroed in both adaptation laws (the estimates cannot learn from torque that was not
//   applied);
// - robust adaptation (both off in the thesis preset): a dead zone on s (the adaptation laws
//   see s_i shrunk towards 0 by s_dead_zone_i, so noise-sized sliding errors do not drive the
//   estimates) and sigma-modification (theta_hat leaks towards theta_hat(0) at `leakage` 1/s,
//   so the estimates stay bounded without relying on the projection box alone), and the
//   same for F_hat towards 0 at `force_leakage` 1/s;
// - velocity: dq is the filtered derivative of the measured angle (the rig has none), or the
//   measurement's dq when it has one;
// - the composite law (off in the thesis preset): theta_hat also learns from the prediction
//   error of the filtered model against the applied torque alpha p_meas, with a least-squares
//   gain P whose start is diag(Ld), the reference's regressor as instrument and the start
//   estimate as a persistent prior (adaptParameters() below; docs/control.md, "Composite
//   adaptation and the valve-lag lead"). It assumes a free tip;
// - the valve-lag lead (off in the thesis preset): the pressure command goes through
//   (1 + T_v s)/(1 + T_d s)^2 (pressure_loop.hpp), with T_v per chamber estimated online
//   (valve_lag_estimator.hpp), so the chamber follows the wanted pressure within 2 T_d.
#pragma once

#include <limits>

#include <Eigen/Cholesky>

#include "softgrip/control/controller.hpp"
#include "softgrip/control/pressure_allocation.hpp"
#include "softgrip/control/pressure_loop.hpp"
#include "softgrip/control/valve_lag_estimator.hpp"
#include "softgrip/control/velocity_filter.hpp"
#include "softgrip/model/regressor.hpp"

namespace softgrip {

/// Gains and settings. The defaults are the `thesis` preset (Table 4.1 for Kv, Kp, Ld,
/// Lambda, no robust modification); adaptive_gain_presets.hpp builds the finger-scaled
/// `normalised` preset. Vectors of size 1 apply to all.
struct AdaptiveSlidingGains {
  Eigen::VectorXd Kv = Eigen::VectorXd::Constant(1, 0.002);   ///< [N m s/rad], n entries
  Eigen::VectorXd Kp = Eigen::VectorXd::Constant(1, 0.015);   ///< [N m/rad], n entries
  Eigen::VectorXd Lambda = Eigen::VectorXd::Constant(1, 10.0);  ///< [1/s], n entries
  /// Parameter adaptation gain Ld, 1 or 3n entries (order of theta_d: masses, K, D).
  Eigen::VectorXd Ld = Eigen::VectorXd::Constant(1, 0.001);
  /// Force adaptation gain P^-1 [N/m] (F_hat' [N/s] = P^-1 J s [m/s]), 1 or 2 entries.
  /// Not in the thesis. F_hat integrates the tip-velocity error, so it acts as an integral
  /// term of gain ~ force_gain |J|^2 Lambda on the bending error (~0.3 N m/(rad s) at the
  /// default); 3 N/m tracks best on the virtual rig, >= 10 N/m starts to oscillate with the
  /// pneumatic lag (scan in docs/control.md).
  Eigen::VectorXd force_gain = Eigen::VectorXd::Constant(1, 3.0);
  /// Dead zone of the adaptation laws on s [rad/s], 1 or n entries (0: none). The laws use
  /// sign(s_i) max(|s_i| - s_dead_zone_i, 0): continuous, so no chattering at the edge.
  Eigen::VectorXd s_dead_zone = Eigen::VectorXd::Zero(1);
  /// Sigma-modification [1/s]: theta_hat' = -Ld Y^T s - leakage (theta_hat - theta_hat(0)).
  double leakage = 0.0;
  /// Sigma-modification of the force estimate [1/s]: F_hat' = P^-1 J s - force_leakage F_hat.
  /// In free motion F = 0, and a constant base-frame F_hat explains much of a stiffness or
  /// mass error (J^T F and K q are nearly collinear over a slow motion); the leak lets the
  /// parameters take over what persists, and keeps F_hat bounded by the persistent error.
  double force_leakage = 0.0;
  bool adapt_parameters = true;
  bool estimate_force = true;
  double force_limit = 2.0;         ///< |F_hat_x|, |F_hat_y| <= force_limit [N]
  Eigen::VectorXd theta_min;        ///< lower bounds (3n), empty: all 0
  Eigen::VectorXd theta_max;        ///< upper bounds (3n), empty: theta_max_factor * initial
  double theta_max_factor = 5.0;
  double velocity_cutoff_hz = 20.0; ///< corner of the velocity filter [Hz]
  double p_max = 2.0;               ///< upper pressure limit [bar]
  /// Slope limit of the command [bar/s]. Set it to the rig's safety.rate_limit_bar_per_s:
  /// then the adaptation laws hold while it binds instead of learning from torque the
  /// supervisor never let through (docs/control.md). Infinity: none (the default).
  double rate_limit = std::numeric_limits<double>::infinity();
  // --- Composite adaptation (off in the thesis preset; docs/control.md, "Composite law") ---
  /// Weight R [rad/(N m s)] of the prediction error in the composite law (0: off, the
  /// gradient law 4-9 alone). With R > 0 the gain Ld becomes the initial covariance of a
  /// least-squares estimate and the law learns from the applied torque alpha p_meas too.
  double composite_weight = 0.0;
  /// Contact guard of the composite law [rad]: a period whose prediction residual |e_i|
  /// exceeds contact_residual x K_i(0) on any segment teaches the composite term nothing (that
  /// period runs the gradient law alone). The prediction assumes a free tip, so a torque that
  /// large is a contact's, and learnt it would become stiffness. 0: no guard.
  double contact_residual = 0.0;
  /// Forgetting rate of the least-squares information towards its start diag(1/Ld) [1/s]:
  /// the memory of the estimate (~1/forgetting s); keeps the gain from vanishing.
  double forgetting = 0.05;
  /// Corner of the critically damped second-order prediction filter [Hz] that yields the
  /// filtered q, dq, ddq and torque of the prediction (no numerical second derivative).
  double prediction_cutoff_hz = 5.0;
  /// The flex chain's lag [s]: the measured pressure is passed through a first-order lag of
  /// this time constant before the prediction, so that torque and angle are compared at the
  /// same instant (the rig's 30 Hz first-order low-pass: 1/(2 pi 30) s; 0: none).
  double sensor_lag = 1.0 / (2.0 * M_PI * 30.0);
  // --- Valve-lag compensation (off in the thesis preset; pressure_loop.hpp, Lead mode) ---
  /// Valve lag T_v per chamber [s], 1 or n entries (0: no compensation). The start value when
  /// estimate_valve_lag is set.
  Eigen::VectorXd valve_lag = Eigen::VectorXd::Zero(1);
  /// Time constant T_d of the lead's low-pass [s]: the chamber then lags by 2 T_d, not T_v.
  double pressure_loop_time = 0.002;
  /// Estimate T_v online from the commands and measured pressures (valve_lag_estimator.hpp).
  bool estimate_valve_lag = false;
  /// The valve's slew limit [bar/s]: samples at it are left out of the lag estimate.
  double valve_slew_limit = 20.0;
};

template <int N>
class AdaptiveSlidingControllerT final : public ControllerT<N> {
 public:
  /// estimate: the controller's model. Lengths, gravity and alpha are taken as known; its
  /// masses, stiffness and damping are the initial parameter estimate theta_hat(0).
  /// @throw std::invalid_argument on a gain of the wrong size or sign, or bounds that do not
  /// contain the initial estimate.
  AdaptiveSlidingControllerT(const FingerModelT<N>& estimate,
                             const AdaptiveSlidingGains& gains = AdaptiveSlidingGains());

  void reset(const MeasurementT<N>& m) override;
  const Vec<N>& step(double dt, const MeasurementT<N>& m, const ReferenceT<N>& r) override;
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return "adaptive_sliding"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return model_.n(); }

  const ThetaVec<N>& thetaHat() const { return theta_hat_; }  ///< [masses, K, D]
  const Vec2& forceHat() const { return f_hat_; }             ///< F_hat [N], base frame
  const Vec<N>& slidingVariable() const { return s_; }        ///< s [rad/s]
  const Vec<N>& torque() const { return tau_; }               ///< commanded torque [N m]
  /// 1/2 s^T M_hat s + 1/2 D_q^T (Kp + Lambda Kv) D_q: the part of V (4-11) the controller
  /// can evaluate (it knows neither M nor the parameter and force errors) [J].
  double lyapunovEstimate() const { return v_hat_; }

  /// The full Lyapunov function (4-11) [J] for a known truth (analysis and tests): true M,
  /// theta and tip force f_true [N], state (q, dq), reference r, and this controller's
  /// current estimates and gains.
  double lyapunov(const FingerModelT<N>& truth, const Vec<N>& q, const Vec<N>& dq,
                  const ReferenceT<N>& r, const Vec2& f_true) const;

  const Vec<N>& Kv() const { return Kv_; }
  const Vec<N>& Kp() const { return Kp_; }
  const Vec<N>& Lambda() const { return Lambda_; }
  const ThetaVec<N>& Ld() const { return Ld_; }  ///< per-parameter adaptation gain
  /// The valve lags the lead uses [s] (estimated online when estimate_valve_lag).
  const Vec<N>& valveLag() const { return loop_.valveLag(); }
  /// Prediction error W theta_hat - (alpha p)_f of the composite law [N m] (0 when off).
  const Vec<N>& predictionError() const { return e_pred_; }

 private:
  void publishSignals(const Vec<N>& dq_hat);
  bool filterPrediction(double dt, const MeasurementT<N>& m, const ReferenceT<N>& r);
  void adaptParameters(double dt, const RegressorMat<N>& Y, bool predict);
  const Vec<N>& valveCommand(double dt, const Vec<N>& p_d, const MeasurementT<N>& m);

  FingerModelT<N> model_;
  mutable FingerDataT<N> data_;
  Vec<N> Kv_, Kp_, Lambda_, dead_zone_;
  double leakage_, force_leakage_;
  ThetaVec<N> Ld_, theta0_, theta_min_, theta_max_, theta_hat_;
  Vec<N> contact_bound_;  ///< |e_i| above it: a contact period (contact_residual K_i(0)) [N m]
  Vec2 Lf_ = Vec2::Constant(3.0), f_hat_ = Vec2::Zero();
  bool adapt_parameters_, estimate_force_;
  double force_limit_;
  PressureAllocationT<N> alloc_;
  VelocityFilterT<N> filter_;
  Vec<N> dqr_, ddqr_, s_, s_eff_, eq_, edq_, tau_;
  ThetaVec<N> ytheta_;
  // composite law
  using ThetaMat = Eigen::Matrix<double, times(3, N), times(3, N)>;
  double composite_weight_, forgetting_, sensor_lag_;
  FingerDataT<N> pdata_, zdata_;           // for W (measured) and Z (reference, instrument)
  VelocityFilterT<N> q_pred_, qd_pred_, tau_pred_;  // the prediction filter on q, q_d, alpha p
  Vec<N> p_seen_, qd_seen_, tau_applied_, ddq_pred_, ddqd_pred_, e_pred_;
  bool pred_started_ = false;
  double pred_time_ = 0.0;                // since the prediction filters started [s]
  double lag_dt_ = std::numeric_limits<double>::quiet_NaN(), lag_step_ = 1.0;  // sensor lag's factor for lag_dt_
  ThetaMat info_, info0_;                 // least-squares information, its start diag(1/Ld)
  Eigen::LLT<ThetaMat> llt_;
  ThetaMat wtw_;                          // W^T W
  ThetaVec<N> step_, wte_;                // the parameter step, W^T e
  // valve-lag compensation
  PressureLoopT<N> loop_;
  bool estimate_lag_;
  ValveLagEstimatorT<N> lag_estimator_;
  Vec<N> u_, p_prev_;
  bool have_prev_ = false;
  double v_hat_ = 0.0;
  ControllerFault fault_ = ControllerFault::Ok;
  SignalSet signals_;
};

using AdaptiveSlidingController2 = AdaptiveSlidingControllerT<2>;
using AdaptiveSlidingController = AdaptiveSlidingControllerT<Dynamic>;

extern template class AdaptiveSlidingControllerT<2>;
extern template class AdaptiveSlidingControllerT<Dynamic>;

/// The controller's Lyapunov function (4-11) as a closed-loop analysis
/// (ClosedLoopOptionsT::analysis); the controller must outlive the run.
template <int N>
auto lyapunovAnalysis(const AdaptiveSlidingControllerT<N>& c) {
  return [&c](const FingerModelT<N>& truth, const Vec<N>& q, const Vec<N>& dq, const ReferenceT<N>& r,
              const Vec2& f) { return c.lyapunov(truth, q, dq, r, f); };
}

}  // namespace softgrip
