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
  return names;
}
}  // namespace

template <int N>
AdaptiveSlidingControllerT<N>::AdaptiveSlidingControllerT(const FingerModelT<N>& estimate,
                                                          const AdaptiveSlidingGains& g)
    : model_(estimate), data_(estimate), leakage_(g.leakage), force_leakage_(g.force_leakage),
      adapt_parameters_(g.adapt_parameters),
      estimate_force_(g.estimate_force), force_limit_(g.force_limit),
      alloc_(estimate.alpha, g.p_max, g.rate_limit), filter_(estimate.n(), g.velocity_cutoff_hz),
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
  if (!(leakage_ >= 0.0) || !std::isfinite(leakage_))
    throw std::invalid_argument("adaptive leakage: expected a finite value >= 0");
  if (!(force_leakage_ >= 0.0) || !std::isfinite(force_leakage_))
    throw std::invalid_argument("adaptive force_leakage: expected a finite value >= 0");
  Lf_ = broadcastGain(g.force_gain, 2, "adaptive force_gain");
  if (!(force_limit_ >= 0.0) || !std::isfinite(force_limit_))
    throw std::invalid_argument("adaptive force_limit: expected a finite value >= 0");
  theta0_ = dynamicParameters(model_);
  if (g.theta_min.size() == 0) {
    theta_min_ = ThetaVec<N>::Zero(3 * n);
  } else if (g.theta_min.size() == 3 * n) {
    theta_min_ = g.theta_min;
  } else {
    throw std::invalid_argument("adaptive theta_min: expected 0 or " + std::to_string(3 * n) +
                                " entries");
  }
  if (g.theta_max.size() == 0) {
    if (!(g.theta_max_factor >= 1.0))
      throw std::invalid_argument("adaptive theta_max_factor: expected >= 1");
    theta_max_ = g.theta_max_factor * theta0_;
  } else if (g.theta_max.size() == 3 * n) {
    theta_max_ = g.theta_max;
  } else {
    throw std::invalid_argument("adaptive theta_max: expected 0 or " + std::to_string(3 * n) +
                                " entries");
  }
  for (int j = 0; j < 3 * n; ++j)
    if (!(theta_min_[j] <= theta0_[j] && theta0_[j] <= theta_max_[j]))
      throw std::invalid_argument("adaptive bounds: theta_min[" + std::to_string(j) +
                                  "] <= initial estimate <= theta_max[" + std::to_string(j) +
                                  "] does not hold");
  theta_hat_ = theta0_;
  dqr_ = ddqr_ = s_ = s_eff_ = eq_ = edq_ = tau_ = Vec<N>::Zero(n);
  ytheta_ = ThetaVec<N>::Zero(3 * n);
}

template <int N>
void AdaptiveSlidingControllerT<N>::reset(const MeasurementT<N>& m) {
  filter_.reset(m.q, m.has_dq ? &m.dq : nullptr);
  theta_hat_ = theta0_;
  f_hat_.setZero();
  s_.setZero();
  tau_.setZero();
  v_hat_ = 0.0;
  alloc_.zero();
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
  const Vec<N>& p = alloc_.allocate(tau_, dt);

  // Anti-windup: s_i > 0 asks for less torque on segment i, s_i < 0 for more. Then the dead
  // zone: the laws see s_i shrunk towards 0 by dead_zone_i.
  for (Eigen::Index i = 0; i < s_.size(); ++i) {
    const double shrunk = std::max(std::abs(s_[i]) - dead_zone_[i], 0.0);
    s_eff_[i] = alloc_.blocks(i, -s_[i]) ? 0.0 : std::copysign(shrunk, s_[i]);
  }

  if (adapt_parameters_) {                              // (4-9), leakage, projection
    ytheta_.noalias() = Y.transpose() * s_eff_;
    theta_hat_ -= dt * (Ld_.cwiseProduct(ytheta_) + leakage_ * (theta_hat_ - theta0_));
    theta_hat_ = theta_hat_.cwiseMax(theta_min_).cwiseMin(theta_max_);
  }
  if (estimate_force_) {                                // (4-8), leakage, projection
    const Vec2 js = data_.J_tip * s_eff_;
    f_hat_ += dt * (Lf_.cwiseProduct(js) - force_leakage_ * f_hat_);
    f_hat_ = f_hat_.cwiseMax(-force_limit_).cwiseMin(force_limit_);
  }
  publishSignals(dq_hat);
  return p;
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
  signals_[k] = v_hat_;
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
