#include "softgrip/control/cartesian_adaptive_controller.hpp"

#include "softgrip/control/input_check.hpp"
#include "softgrip/control/pid_controller.hpp"  // broadcastGain

namespace softgrip {

namespace {
std::vector<std::string> cartesianSignalNames(int n) {
  std::vector<std::string> names;
  auto per_segment = [&](const std::string& base) {
    for (int i = 1; i <= n; ++i) names.push_back(base + std::to_string(i));
  };
  // x_hat: the tip the controller uses (camera carried to now); xk_hat: its kinematic model
  // alone, Y_k(q) L_hat, which converges to the measured tip as L_hat learns the bent finger.
  for (const char* s : {"x_hat", "y_hat", "xk_hat", "yk_hat", "ex", "ey"}) names.push_back(s);
  per_segment("s_");
  per_segment("length_hat_");
  per_segment("mass_hat_");
  per_segment("stiffness_hat_");
  per_segment("damping_hat_");
  per_segment("alpha_hat_");
  per_segment("tau_");
  per_segment("torque_hat_");
  names.push_back("tip_from_camera");
  names.push_back("fx_hat");
  names.push_back("fy_hat");
  // the load observer's force and how many camera samples it took as a jump of the load
  for (const char* s : {"fx_obs", "fy_obs", "load_jumps"}) names.push_back(s);
  return names;
}

// The observer's force box is the controller's force_limit (one bound on every force estimate).
TipLoadObserverSettings observerSettings(const CartesianAdaptiveGains& g) {
  TipLoadObserverSettings s = g.observer;
  s.force_limit = g.force_limit;
  return s;
}

void requirePositive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("cartesian adaptive ") + what + ": expected a finite value > 0");
}
}  // namespace

CartesianAdaptiveGains cartesianThesisGains() {
  CartesianAdaptiveGains g;
  g.Kp = 50.0;
  g.Kv = 10.0;
  g.lambda = 3.0;
  g.Ld = Eigen::VectorXd::Constant(1, 0.01);
  g.Lk = Eigen::VectorXd::Constant(1, 1.6);
  g.La = Eigen::VectorXd::Constant(1, 0.0);
  g.prediction_gain = 0.0;  // eq. 5-17 alone
  g.force_gain = Eigen::VectorXd::Constant(1, 0.0);  // eq. 5-15 has no force estimate
  g.load_observer = false;  // eq. 5-17's length law
  return g;
}

template <int N>
CartesianAdaptiveControllerT<N>::CartesianAdaptiveControllerT(const FingerModelT<N>& estimate,
                                                              const CartesianAdaptiveGains& g)
    : model_(estimate), kin_(estimate), data_(estimate), kin_data_(estimate), Kp_(g.Kp), Kv_(g.Kv),
      lambda_(g.lambda), mu_(g.singularity_damping), dead_zone_(g.tip_dead_zone),
      alloc_(estimate.alpha, g.p_max, g.rate_limit),
      loop_(broadcastGain(g.valve_lag, estimate.n(), "cartesian adaptive valve_lag"), g.pressure_loop_time, g.p_max,
            PressureLoopMode::Lead, g.rate_limit),
      filter_(estimate.n(), g.velocity_cutoff_hz),
      tips_(estimate.n()), use_observer_(g.load_observer),
      observer_(estimate.n(), observerSettings(g)),
      signals_(cartesianSignalNames(estimate.n())) {
  model_.validate();
  const int n = model_.n();
  if (!(Kp_ >= 0.0) || !(Kv_ >= 0.0) || !std::isfinite(Kp_) || !std::isfinite(Kv_))
    throw std::invalid_argument("cartesian adaptive Kp, Kv: expected finite values >= 0");
  requirePositive(lambda_, "lambda");
  requirePositive(mu_, "singularity_damping");
  if (!(g.prediction_gain >= 0.0) || !std::isfinite(g.prediction_gain))
    throw std::invalid_argument("cartesian adaptive prediction_gain: expected a finite value >= 0");
  gamma_p_ = g.prediction_gain;
  if (!(dead_zone_ >= 0.0)) throw std::invalid_argument("cartesian adaptive tip_dead_zone: expected >= 0");
  if (!(g.length_min_factor > 0.0 && g.length_min_factor <= 1.0 && g.length_max_factor >= 1.0))
    throw std::invalid_argument("cartesian adaptive length bounds: need 0 < min_factor <= 1 <= max_factor");
  if (!(g.alpha_min_factor > 0.0 && g.alpha_min_factor <= 1.0 && g.alpha_max_factor >= 1.0))
    throw std::invalid_argument("cartesian adaptive alpha bounds: need 0 < min_factor <= 1 <= max_factor");
  if (!(g.theta_max_factor >= 1.0)) throw std::invalid_argument("cartesian adaptive theta_max_factor: expected >= 1");
  Ld_ = broadcastGain(g.Ld, 3 * n, "cartesian adaptive Ld");
  Lk_ = broadcastGain(g.Lk, n, "cartesian adaptive Lk");
  La_ = broadcastGain(g.La, n, "cartesian adaptive La");
  Lf_ = broadcastGain(g.force_gain, 2, "cartesian adaptive force_gain");
  force_limit_ = g.force_limit;
  Gd_ = broadcastGain(g.torque_gain, n, "cartesian adaptive torque_gain");
  torque_limit_ = g.torque_limit;
  if (!(torque_limit_ >= 0.0) || !std::isfinite(torque_limit_))
    throw std::invalid_argument("cartesian adaptive torque_limit: expected a finite value >= 0");
  force_leakage_ = g.force_leakage;
  if (!(force_limit_ >= 0.0) || !std::isfinite(force_limit_))
    throw std::invalid_argument("cartesian adaptive force_limit: expected a finite value >= 0");
  if (!(force_leakage_ >= 0.0) || !std::isfinite(force_leakage_))
    throw std::invalid_argument("cartesian adaptive force_leakage: expected a finite value >= 0");
  theta0_ = dynamicParameters(model_);
  theta_max_ = g.theta_max_factor * theta0_;
  theta_hat_ = theta0_;
  ytheta_ = ThetaVec<N>::Zero(3 * n);
  L0_ = model_.length;
  L_min_ = g.length_min_factor * L0_;
  L_max_ = g.length_max_factor * L0_;
  alpha0_ = model_.alpha;
  alpha_min_ = g.alpha_min_factor * alpha0_;
  alpha_max_ = g.alpha_max_factor * alpha0_;
  L_hat_ = L0_;
  alpha_hat_ = alpha0_;
  dqr_ = ddqr_ = s_ = s_eff_ = tau_ = tmp_ = d_hat_ = Vec<N>::Zero(n);
  YJ_.setZero(2, n);
  observer_.reset(L0_, L_min_, L_max_);
  if (!(g.angle_lag >= 0.0) || !std::isfinite(g.angle_lag))
    throw std::invalid_argument("cartesian adaptive angle_lag: expected a finite value >= 0");
  if (use_observer_) tips_.setAngleLag(g.angle_lag);
  if (!(g.camera_residual_time >= 0.0) || !std::isfinite(g.camera_residual_time))
    throw std::invalid_argument("cartesian adaptive camera_residual_time: expected a finite value >= 0");
  tips_.setResidualTime(g.camera_residual_time);
}

template <int N>
void CartesianAdaptiveControllerT<N>::reset(const MeasurementT<N>& m) {
  filter_.reset(m.q, m.has_dq ? &m.dq : nullptr);
  tips_.reset();
  theta_hat_ = theta0_;
  L_hat_ = L0_;
  alpha_hat_ = alpha0_;
  kin_.length = L_hat_;
  alloc_.setAlpha(alpha_hat_);
  s_.setZero();
  tau_.setZero();
  e_.setZero();
  de_.setZero();
  F_.setZero();
  f_hat_.setZero();
  d_hat_.setZero();
  f_obs_.setZero();
  observer_.reset(L0_, L_min_, L_max_);
  alloc_.zero();
  loop_.clear();
  fault_ = ControllerFault::Ok;
  signals_.clear();
}

template <int N>
const Vec<N>& CartesianAdaptiveControllerT<N>::step(double dt, const MeasurementT<N>& m,
                                                    const TipReference& r) {
  fault_ = checkControllerInputs(dt, m, r);
  if (fault_ != ControllerFault::Ok) {
    tau_.setZero();
    loop_.clear();
    return alloc_.zero();
  }
  if (m.has_dq) filter_.reset(m.q, &m.dq); else filter_.update(dt, m.q);
  const Vec<N>& dq = m.has_dq ? m.dq : filter_.rate();

  // Task-space errors through the estimated kinematics (one kinematics pass with L_hat
  // serves the tip estimate, J_hat, its rate and Y_J).
  const Vec2& x = estimateTip(m);
  computeKinematicsDerivatives(kin_, kin_data_, dq);
  const Mat2N<N>& J = kin_data_.J_tip;
  e_ = x - r.x;
  de_.noalias() = J * dq;
  v_tip_ = de_;  // the tip's velocity, for the observer's timing noise at the next sample
  de_ -= r.dx;
  const Vec2 dx_r = r.dx - lambda_ * e_;
  const Vec2 ddx_r = r.ddx - lambda_ * de_;
  dampedInverseApply<N>(J, mu_, dx_r, dqr_);
  const Vec2 acc = ddx_r - kin_data_.dJ_tip * dqr_;
  dampedInverseApply<N>(J, mu_, acc, ddqr_);
  s_ = dq - dqr_;

  // Control law (5-15): regressor torque minus the task-space PD through J_hat^T.
  F_ = Kv_ * de_ + Kp_ * e_;
  const RegressorMat<N>& Y = dynamicRegressor(model_, data_, m.q, dq, dqr_, ddqr_);
  tau_.noalias() = Y * theta_hat_;
  tau_.noalias() -= J.transpose() * (F_ + f_hat_ + f_obs_);
  tau_ += d_hat_;
  const Vec<N>& p = alloc_.allocate(tau_, dt);

  // Anti-windup: a segment clipped in the direction s asks for teaches nothing.
  bool any_blocked = false;
  for (Eigen::Index i = 0; i < s_.size(); ++i) {
    const bool blocked = alloc_.blocks(i, -s_[i]);
    s_eff_[i] = blocked ? 0.0 : s_[i];
    any_blocked = any_blocked || blocked;
  }
  // (5-16) dynamic parameters, projected onto [0, theta_max].
  ytheta_.noalias() = Y.transpose() * s_eff_;
  theta_hat_ -= dt * Ld_.cwiseProduct(ytheta_);
  theta_hat_ = theta_hat_.cwiseMax(0.0).cwiseMin(theta_max_);
  // Actuator gains: alpha_hat' = La p .* s, projected onto [alpha_min, alpha_max].
  alpha_hat_ += dt * La_.cwiseProduct(p.cwiseProduct(s_eff_));
  alpha_hat_ = alpha_hat_.cwiseMax(alpha_min_).cwiseMin(alpha_max_);
  alloc_.setAlpha(alpha_hat_);
  // The external tip force, projected onto the box |f_hat_i| <= force_limit.
  const Vec2 js = J * s_eff_;
  f_hat_ += dt * (Lf_.cwiseProduct(js) - force_leakage_ * f_hat_);
  f_hat_ = f_hat_.cwiseMax(-force_limit_).cwiseMin(force_limit_);
  // The joint torque bias (a constant column of the regressor), projected onto its box.
  d_hat_ -= dt * Gd_.cwiseProduct(s_eff_);
  d_hat_ = d_hat_.cwiseMax(-torque_limit_).cwiseMin(torque_limit_);
  adaptLengths(dt, dq, any_blocked);
  x_kin_ = kin_data_.tip;  // Y_k(q) L_hat with the L_hat this step started from
  publishSignals();
  // The laws above learn from the wanted pressure p; the valve gets it through the lead.
  return loop_.enabled() ? loop_.command(dt, p, m.p) : p;
}

// The tip now, and one kinematics pass with L_hat at q (J_hat, Y_J and the tip from it).
// With the load observer a new camera sample first updates L_hat and f_obs, and the camera
// is carried to now by the deflected kinematics w(q) (tip_load_observer.hpp).
template <int N>
const Vec2& CartesianAdaptiveControllerT<N>::estimateTip(const MeasurementT<N>& m) {
  if (!use_observer_) {
    kin_.length = L_hat_;
    computeKinematics(kin_, kin_data_, m.q);
    return tips_.update(m, kin_data_.tip, L_hat_);
  }
  if (tips_.record(m)) {
    observer_.update(tips_.captureAngles(), tips_.cameraTip(), tips_.cameraTime(), v_tip_);
    L_hat_ = observer_.lengths();
    f_obs_ = observer_.force();
    x_cap_ = observer_.predict(tips_.captureAngles());
  }
  kin_.length = L_hat_;
  computeKinematics(kin_, kin_data_, m.q);
  if (!tips_.hasCamera()) return tips_.carry(kin_data_.tip, kin_data_.tip);  // curvature only
  const Vec2 e1 = m.q.size() >= 2 ? Vec2(kin_data_.base.col(1)) : Vec2::Zero();
  return tips_.carry(observer_.deflect(kin_data_.tip, e1), x_cap_);
}

template <int N>
void CartesianAdaptiveControllerT<N>::adaptLengths(double dt, const Vec<N>& dq, bool any_blocked) {
  if (use_observer_) return;  // the observer's lengths
  // (5-17) lengths, from the position error (the estimated task velocity needs this form);
  // held while any segment saturates: the tip did not go where the law assumed it was sent.
  if (!any_blocked) {
    const double en = e_.norm();
    const double shrink = en > dead_zone_ ? (en - dead_zone_) / en : 0.0;
    // Y_J from this step's kinematics: column j is (dphi_j E t_j + dq_j t'_j) / L_hat_j, t_j the
    // chord of segment j (the same as velocityRegressor, without another PCC pass).
    double dphi = 0.0;
    for (Eigen::Index j = 0; j < dq.size(); ++j) {
      const Vec2 t = kin_data_.seg_tip.col(j), td = kin_data_.seg_tip_d1.col(j);
      YJ_.col(j) = (dphi * Vec2(t.y(), -t.x()) + dq[j] * td) / L_hat_[j];
      dphi += dq[j];
    }
    const Vec2 ew = (Kp_ + lambda_ * Kv_) * shrink * e_;
    tmp_.noalias() = YJ_.transpose() * ew;
    if (gamma_p_ > 0.0 && tips_.hasCamera()) {  // the composite (prediction) term
      const Mat2N<N>& Yc = tips_.captureRegressor();
      const Vec2 eps = tips_.cameraTip() - Yc * L_hat_;
      tmp_.noalias() += Yc.transpose() * Vec2(gamma_p_ * eps);
    }
    L_hat_ += dt * Lk_.cwiseProduct(tmp_);
    L_hat_ = L_hat_.cwiseMax(L_min_).cwiseMin(L_max_);
  }
}

template <int N>
void CartesianAdaptiveControllerT<N>::publishSignals() {
  const int n = model_.n();
  int k = 0;
  signals_.set(k, tips_.tip()); k += 2;
  signals_.set(k, x_kin_); k += 2;
  signals_.set(k, e_); k += 2;
  signals_.set(k, s_); k += n;
  signals_.set(k, L_hat_); k += n;
  signals_.set(k, theta_hat_); k += 3 * n;
  signals_.set(k, alpha_hat_); k += n;
  signals_.set(k, tau_); k += n;
  signals_.set(k, d_hat_); k += n;
  signals_[k++] = tips_.hasCamera() ? 1.0 : 0.0;
  signals_.set(k, f_hat_); k += 2;
  signals_.set(k, f_obs_); k += 2;
  signals_[k] = observer_.jumps();
}

template <int N>
double CartesianAdaptiveControllerT<N>::lyapunov(const FingerModelT<N>& truth, const Vec<N>& q,
                                                 const Vec<N>& dq, const TipReference& r,
                                                 const Vec2& f_true) const {
  // s and e as the controller defines them, from the true state and this controller's
  // current kinematic estimate; the true tip from the truth's lengths.
  FingerModelT<N> kin = kin_;
  kin.length = L_hat_;
  FingerDataT<N> dk(kin), d(truth);
  computeKinematics(kin, dk, q);
  const Vec2 e = tipFromLengths<N>(q, truth.length) - r.x;
  Vec<N> dqr(q.size());
  dampedInverseApply<N>(dk.J_tip, mu_, Vec2(r.dx - lambda_ * e), dqr);
  const Vec<N> s = dq - dqr;
  computeDynamics(truth, d, q, dq);
  double v = 0.5 * s.dot(d.M * s) + 0.5 * (Kp_ + lambda_ * Kv_) * e.squaredNorm();
  const ThetaVec<N> dth = dynamicParameters(truth) - theta_hat_;
  for (Eigen::Index j = 0; j < dth.size(); ++j)
    if (Ld_[j] > 0.0) v += 0.5 * dth[j] * dth[j] / Ld_[j];
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double dl = truth.length[i] - L_hat_[i], da = truth.alpha[i] - alpha_hat_[i];
    if (Lk_[i] > 0.0) v += 0.5 * dl * dl / Lk_[i];
    if (La_[i] > 0.0) v += 0.5 * da * da / La_[i];
  }
  for (int i = 0; i < 2; ++i) {
    const double df = f_true[i] - f_hat_[i];
    if (Lf_[i] > 0.0) v += 0.5 * df * df / Lf_[i];
  }
  for (Eigen::Index i = 0; i < q.size(); ++i)  // the truth has no torque bias: d = 0
    if (Gd_[i] > 0.0) v += 0.5 * d_hat_[i] * d_hat_[i] / Gd_[i];
  return v;
}

template class CartesianAdaptiveControllerT<2>;
template class CartesianAdaptiveControllerT<Dynamic>;

}  // namespace softgrip
