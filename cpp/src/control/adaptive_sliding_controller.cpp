#include "softgrip/control/adaptive_sliding_controller.hpp"

#include "softgrip/control/input_check.hpp"
#include "softgrip/control/pid_controller.hpp"  // broadcastGain

namespace softgrip {

namespace {
std::vector<std::string> adaptiveSignalNames(int n) {
  std::vector<std::string> names;
  auto per_segment = [&](const std::string& base) {
    for (int i = 1; i <= n; ++i) names.push_back(base + std::to_string(i));
  };
  per_segment("s_");
  per_segment("mass_hat_");
  per_segment("stiffness_hat_");
  per_segment("damping_hat_");
  names.push_back("fx_hat");
  names.push_back("fy_hat");
  per_segment("dq_hat_");
  per_segment("tau_");
  names.push_back("V_hat");
  per_segment("valve_lag_");
  per_segment("e_pred_");
  return names;
}

void requireNonNegative(double v, const char* name, const char* unit = "") {
  if (!(v >= 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("adaptive ") + name + ": expected a finite value >= 0" + unit);
}

// A box bound of theta: `given` (3n entries), or `fallback` when none are given.
template <int N>
ThetaVec<N> thetaBound(const Eigen::VectorXd& given, const ThetaVec<N>& fallback, const char* name) {
  if (given.size() == 0) return fallback;
  if (given.size() != fallback.size())
    throw std::invalid_argument(std::string("adaptive ") + name + ": expected 0 or " + std::to_string(fallback.size()) +
                                " entries");
  return given;
}
}  // namespace

template <int N>
AdaptiveSlidingControllerT<N>::AdaptiveSlidingControllerT(const FingerModelT<N>& estimate,
                                                          const AdaptiveSlidingGains& g)
    : model_(estimate), data_(estimate), leakage_(g.leakage), force_leakage_(g.force_leakage),
      adapt_parameters_(g.adapt_parameters),
      estimate_force_(g.estimate_force), force_limit_(g.force_limit),
      alloc_(estimate.alpha, g.p_max, g.rate_limit), filter_(estimate.n(), g.velocity_cutoff_hz),
      composite_weight_(g.composite_weight), forgetting_(g.forgetting), sensor_lag_(g.sensor_lag),
      pdata_(estimate), zdata_(estimate), q_pred_(estimate.n(), g.prediction_cutoff_hz),
      qd_pred_(estimate.n(), g.prediction_cutoff_hz),
      tau_pred_(estimate.n(), g.prediction_cutoff_hz),
      loop_(broadcastGain(g.valve_lag, estimate.n(), "adaptive valve_lag"), g.pressure_loop_time,
            g.p_max, PressureLoopMode::Lead),
      estimate_lag_(g.estimate_valve_lag),
      signals_(adaptiveSignalNames(estimate.n())) {
  model_.validate();
  const int n = model_.n();
  Kv_ = broadcastGain(g.Kv, n, "adaptive Kv");
  Kp_ = broadcastGain(g.Kp, n, "adaptive Kp");
  Lambda_ = broadcastGain(g.Lambda, n, "adaptive Lambda");
  for (int i = 0; i < n; ++i)
    if (!(Lambda_[i] > 0.0))
      throw std::invalid_argument("adaptive Lambda[" + std::to_string(i) + "]: expected > 0");
  Ld_ = broadcastGain(g.Ld, 3 * n, "adaptive Ld");
  dead_zone_ = broadcastGain(g.s_dead_zone, n, "adaptive s_dead_zone");
  requireNonNegative(leakage_, "leakage");
  requireNonNegative(force_leakage_, "force_leakage");
  Lf_ = broadcastGain(g.force_gain, 2, "adaptive force_gain");
  requireNonNegative(force_limit_, "force_limit");
  theta0_ = dynamicParameters(model_);
  requireNonNegative(g.contact_residual, "contact_residual", " [rad]");
  contact_bound_ = g.contact_residual * theta0_.segment(n, n).cwiseAbs();
  if (g.contact_residual == 0.0) contact_bound_.setConstant(std::numeric_limits<double>::infinity());
  theta_min_ = thetaBound<N>(g.theta_min, ThetaVec<N>::Zero(3 * n), "theta_min");
  if (g.theta_max.size() == 0 && !(g.theta_max_factor >= 1.0))
    throw std::invalid_argument("adaptive theta_max_factor: expected >= 1");
  theta_max_ = thetaBound<N>(g.theta_max, g.theta_max_factor * theta0_, "theta_max");
  for (int j = 0; j < 3 * n; ++j)
    if (!(theta_min_[j] <= theta0_[j] && theta0_[j] <= theta_max_[j]))
      throw std::invalid_argument("adaptive bounds: theta_min[" + std::to_string(j) +
                                  "] <= initial estimate <= theta_max[" + std::to_string(j) +
                                  "] does not hold");
  theta_hat_ = theta0_;
  dqr_ = ddqr_ = s_ = s_eff_ = eq_ = edq_ = tau_ = Vec<N>::Zero(n);
  ytheta_ = ThetaVec<N>::Zero(3 * n);
  requireNonNegative(composite_weight_, "composite_weight");
  requireNonNegative(forgetting_, "forgetting");
  requireNonNegative(sensor_lag_, "sensor_lag", " [s]");
  for (Eigen::Index j = 0; j < Ld_.size(); ++j)
    if (composite_weight_ > 0.0 && !(Ld_[j] > 0.0))
      throw std::invalid_argument("adaptive Ld[" + std::to_string(j) +
                                  "]: the composite law needs every Ld > 0 (its initial covariance)");
  p_seen_ = qd_seen_ = tau_applied_ = ddq_pred_ = ddqd_pred_ = e_pred_ = u_ = p_prev_ = Vec<N>::Zero(n);
  info0_ = ThetaMat::Zero(3 * n, 3 * n);
  if (composite_weight_ > 0.0) info0_.diagonal() = Ld_.cwiseInverse();
  info_ = wtw_ = info0_;
  step_ = wte_ = ThetaVec<N>::Zero(3 * n);
  if (estimate_lag_) {
    const Vec<N> lag0 = loop_.valveLag();
    for (int i = 0; i < n; ++i)
      if (!(lag0[i] > 0.0))
        throw std::invalid_argument("adaptive estimate_valve_lag: needs a start valve_lag > 0 for "
                                    "every chamber");
    // prior worth 1 bar^2 of excitation (well under a second of motion), memory 20 s
    lag_estimator_ = ValveLagEstimatorT<N>(lag0, 0.05, 0.05, g.valve_slew_limit);
  }
}

template <int N>
void AdaptiveSlidingControllerT<N>::reset(const MeasurementT<N>& m) {
  filter_.reset(m.q, m.has_dq ? &m.dq : nullptr);
  theta_hat_ = theta0_;
  info_ = info0_;
  e_pred_.setZero();
  have_prev_ = false;
  if (estimate_lag_) {
    lag_estimator_.reset();
    loop_.setValveLag(lag_estimator_.lag());
  }
  f_hat_.setZero();
  s_.setZero();
  tau_.setZero();
  v_hat_ = 0.0;
  alloc_.zero();
  loop_.clear();
  pred_started_ = false;
  fault_ = ControllerFault::Ok;
  signals_.clear();
}

// Eqs. 4-2, 4-3, 4-7, 4-8, 4-9; units: q [rad], dt [s], torque [N m], pressure [bar].
template <int N>
const Vec<N>& AdaptiveSlidingControllerT<N>::step(double dt, const MeasurementT<N>& m,
                                                  const ReferenceT<N>& r) {
  fault_ = checkControllerInputs(dt, m, r);
  if (fault_ != ControllerFault::Ok) {
    tau_.setZero();
    return alloc_.zero();
  }
  if (m.has_dq) filter_.reset(m.q, &m.dq); else filter_.update(dt, m.q);
  const Vec<N>& dq_hat = m.has_dq ? m.dq : filter_.rate();

  eq_ = m.q - r.q;                                      // D_q
  edq_ = dq_hat - r.dq;                                 // D_dq
  dqr_ = r.dq - Lambda_.cwiseProduct(eq_);              // (4-3)
  ddqr_ = r.ddq - Lambda_.cwiseProduct(edq_);           // its derivative
  s_ = edq_ + Lambda_.cwiseProduct(eq_);                // (4-2) = (4-14)

  const RegressorMat<N>& Y = dynamicRegressor(model_, data_, m.q, dq_hat, dqr_, ddqr_);
  tau_.noalias() = Y * theta_hat_;                      // (4-7)
  tau_ -= Kv_.cwiseProduct(edq_) + Kp_.cwiseProduct(eq_);
  if (estimate_force_) tau_.noalias() -= data_.J_tip.transpose() * f_hat_;
  const Vec<N>& p_d = alloc_.allocate(tau_, dt);

  // Anti-windup: s_i > 0 asks for less torque on segment i, s_i < 0 for more. Then the dead
  // zone: the laws see s_i shrunk towards 0 by dead_zone_i.
  for (Eigen::Index i = 0; i < s_.size(); ++i) {
    const double shrunk = std::max(std::abs(s_[i]) - dead_zone_[i], 0.0);
    s_eff_[i] = alloc_.blocks(i, -s_[i]) ? 0.0 : std::copysign(shrunk, s_[i]);
  }

  bool predict = composite_weight_ > 0.0 && adapt_parameters_ && m.has_p;
  if (predict) predict = filterPrediction(dt, m, r);
  if (adapt_parameters_) adaptParameters(dt, Y, predict);
  if (estimate_force_) {                                // (4-8), leakage, projection
    const Vec2 js = data_.J_tip * s_eff_;
    f_hat_ += dt * (Lf_.cwiseProduct(js) - force_leakage_ * f_hat_);
    f_hat_ = f_hat_.cwiseMax(-force_limit_).cwiseMin(force_limit_);
  }
  publishSignals(dq_hat);
  return valveCommand(dt, p_d, m);
}

// The prediction filter H(s) = w^2 / (s + w)^2 on the angle gives q_f, dq_f and
// ddq_f = w^2 (q - q_f) - 2 w dq_f; the same filter on the applied torque alpha p gives
// (alpha p)_f. The pressure is first lagged like the flex chain lags the angle. The reference
// angle goes through the same lag and filter: its regressor Z = W(q_d,f, dq_d,f, ddq_d,f) is
// the instrument of the law below. The filters start at rest, as if the finger had rested at
// its first reading with its first pressure; when it did not (a start away from equilibrium),
// the filtered torque balance is off by a transient ~ (1 + w t) e^(-w t) of the whole mismatch,
// and learnt from while the information is still small it throws the estimates far off
// (measured: K to 5 % of the truth within 50 ms). So the law learns only after the warm-up
// 8 / w (0.25 s at 5 Hz), when that transient is < 0.3 %. Returns whether the prediction is
// ready.
template <int N>
bool AdaptiveSlidingControllerT<N>::filterPrediction(double dt, const MeasurementT<N>& m,
                                                     const ReferenceT<N>& r) {
  if (!pred_started_) {
    p_seen_ = m.p;
    qd_seen_ = r.q;
    tau_applied_ = model_.alpha.cwiseProduct(p_seen_);
    q_pred_.reset(m.q);
    qd_pred_.reset(r.q);
    tau_pred_.reset(tau_applied_);
    pred_started_ = true;
    pred_time_ = 0.0;
  } else {
    if (dt != lag_dt_) {  // the lag's step factor, kept while the period stays the same
      lag_step_ = sensor_lag_ > 0.0 ? -std::expm1(-dt / sensor_lag_) : 1.0;
      lag_dt_ = dt;
    }
    const double a = lag_step_;
    p_seen_ += a * (m.p - p_seen_);
    qd_seen_ += a * (r.q - qd_seen_);
  }
  q_pred_.update(dt, m.q);
  qd_pred_.update(dt, qd_seen_);
  tau_applied_ = model_.alpha.cwiseProduct(p_seen_);  // a member: a temporary would allocate
  tau_pred_.update(dt, tau_applied_);
  const double w = q_pred_.cornerRadPerSecond();
  ddq_pred_ = w * w * (m.q - q_pred_.filtered()) - 2.0 * w * q_pred_.rate();
  ddqd_pred_ = w * w * (qd_seen_ - qd_pred_.filtered()) - 2.0 * w * qd_pred_.rate();
  pred_time_ += dt;
  return pred_time_ >= 8.0 / w;
}

// Gradient law (4-9), or the composite law when predicting:
//   theta_hat' = -P (Y^T s + R Z^T e + forgetting diag(1/Ld) (theta_hat - theta(0))),
//   e = W theta_hat - (alpha p)_f,   d/dt P^-1 = R Z^T Z - forgetting (P^-1 - diag(1/Ld)),
// then sigma-modification and the projection box. Without the tracking term this is the
// exponentially weighted least-squares fit with the start estimate as a persistent prior: the
// prior's pull goes through P, so it vanishes along well-excited directions (no bias there,
// unlike a plain leak towards a wrong start) and acts at `forgetting` 1/s along unexcited ones
// (a hold under noise: it stops the tracking term's drift of the damping). W is the regressor of the measured angle,
// Z that of the reference (an instrument). With Z = W this is the least-squares composite law
// (Slotine and Li), but the flex noise in W's velocity and acceleration columns is in W and not
// in the measured torque, so least squares shrinks those estimates towards 0: holding still
// under 10 mrad of noise it drove the damping to 9 % of the truth in 240 s. Z carries no
// measurement noise, so E[Z^T e] = 0 at the truth (instrumental variables), and while the
// finger tracks, Z ~ W and the law converges like least squares. A motion that does not
// excite a parameter (a hold: dq_d = 0) leaves it to its prior instead of to the noise.
template <int N>
void AdaptiveSlidingControllerT<N>::adaptParameters(double dt, const RegressorMat<N>& Y, bool predict) {
  ytheta_.noalias() = Y.transpose() * s_eff_;
  const RegressorMat<N>* Z = nullptr;
  if (predict) {
    const RegressorMat<N>& W = dynamicRegressor(model_, pdata_, q_pred_.filtered(), q_pred_.rate(),
                                                q_pred_.rate(), ddq_pred_);
    Z = &dynamicRegressor(model_, zdata_, qd_pred_.filtered(), qd_pred_.rate(), qd_pred_.rate(), ddqd_pred_);
    e_pred_.noalias() = W * theta_hat_;
    e_pred_ -= tau_pred_.filtered();
    predict = (e_pred_.cwiseAbs().array() <= contact_bound_.array()).all();  // else a contact's torque
  }
  if (predict) {
    // (each product into its own preallocated result: a scaled product needs a temporary,
    // and step() must not allocate at Dynamic size)
    wte_.noalias() = Z->transpose() * e_pred_;
    ytheta_ += composite_weight_ * wte_;
    // the prior's pull: forgetting diag(1/Ld) (theta_hat - theta(0)), through P below
    ytheta_ += forgetting_ * info0_.diagonal().cwiseProduct(theta_hat_ - theta0_);
    wtw_.noalias() = Z->transpose() * *Z;
    info_ += dt * (composite_weight_ * wtw_ - forgetting_ * (info_ - info0_));
    llt_.compute(info_);
    step_ = ytheta_;
    llt_.solveInPlace(step_);
  } else {
    step_ = Ld_.cwiseProduct(ytheta_);
  }
  theta_hat_ -= dt * (step_ + leakage_ * (theta_hat_ - theta0_));
  theta_hat_ = theta_hat_.cwiseMax(theta_min_).cwiseMin(theta_max_);
}

// The valve command: the wanted pressure p_d through the lead (1 + T_v s)/(1 + T_d s)^2 when a
// valve lag is set, with T_v estimated from the last command and the pressure it produced;
// the same slope limit as the allocation (the supervisor's), so that the estimator sees the
// command the valve really got.
template <int N>
const Vec<N>& AdaptiveSlidingControllerT<N>::valveCommand(double dt, const Vec<N>& p_d,
                                                          const MeasurementT<N>& m) {
  if (!loop_.enabled()) return p_d;
  if (estimate_lag_ && m.has_p) {
    if (have_prev_) loop_.setValveLag(lag_estimator_.update(dt, u_, p_prev_, m.p));
    else lag_estimator_.start(m.p);
    p_prev_ = m.p;
  }
  const Vec<N>& u = loop_.command(dt, p_d, m.p);
  const double step = alloc_.rateLimit() * dt;
  if (have_prev_ && std::isfinite(step)) u_ = u.cwiseMax((u_.array() - step).matrix()).cwiseMin((u_.array() + step).matrix());
  else u_ = u;
  have_prev_ = m.has_p;
  return u_;
}

template <int N>
void AdaptiveSlidingControllerT<N>::publishSignals(const Vec<N>& dq_hat) {
  const int n = model_.n();
  // M_hat from the Jacobians dynamicRegressor left in data_ and the mass estimates.
  double ts = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto Jc = data_.J_com.template block<2, N>(2 * i, 0, 2, n);
    ts += theta_hat_[i] * (Jc * s_).squaredNorm();
  }
  v_hat_ = 0.5 * ts + 0.5 * eq_.dot((Kp_ + Lambda_.cwiseProduct(Kv_)).cwiseProduct(eq_));
  int k = 0;
  signals_.set(k, s_); k += n;
  signals_.set(k, theta_hat_); k += 3 * n;
  signals_.set(k, f_hat_); k += 2;
  signals_.set(k, dq_hat); k += n;
  signals_.set(k, tau_); k += n;
  signals_[k] = v_hat_; k += 1;
  signals_.set(k, loop_.valveLag()); k += n;
  signals_.set(k, e_pred_);
}

template <int N>
double AdaptiveSlidingControllerT<N>::lyapunov(const FingerModelT<N>& truth, const Vec<N>& q,
                                               const Vec<N>& dq, const ReferenceT<N>& r,
                                               const Vec2& f_true) const {
  FingerDataT<N> d(truth);
  computeDynamics(truth, d, q, dq);
  const Vec<N> eq = q - r.q;
  const Vec<N> s = (dq - r.dq) + Lambda_.cwiseProduct(eq);
  double v = 0.5 * s.dot(d.M * s);
  v += 0.5 * eq.dot((Kp_ + Lambda_.cwiseProduct(Kv_)).cwiseProduct(eq));
  if (adapt_parameters_) {
    const ThetaVec<N> dth = dynamicParameters(truth) - theta_hat_;
    for (Eigen::Index j = 0; j < dth.size(); ++j)
      if (Ld_[j] > 0.0) v += 0.5 * dth[j] * dth[j] / Ld_[j];
  }
  if (estimate_force_) {
    const Vec2 df = f_true - f_hat_;
    for (int j = 0; j < 2; ++j)
      if (Lf_[j] > 0.0) v += 0.5 * df[j] * df[j] / Lf_[j];
  }
  return v;
}

template class AdaptiveSlidingControllerT<2>;
template class AdaptiveSlidingControllerT<Dynamic>;

}  // namespace softgrip
