#include "softgrip/control/pid_controller.hpp"

#include "softgrip/control/input_check.hpp"

namespace softgrip {

Eigen::VectorXd broadcastGain(const Eigen::VectorXd& g, int n, const char* what) {
  if (g.size() != 1 && g.size() != n)
    throw std::invalid_argument(std::string(what) + ": expected 1 or " + std::to_string(n) +
                                " entries, got " + std::to_string(g.size()));
  Eigen::VectorXd out = g.size() == 1 ? Eigen::VectorXd::Constant(n, g[0]) : g;
  for (int i = 0; i < n; ++i)
    if (!(out[i] >= 0.0) || !std::isfinite(out[i]))
      throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] = " +
                                  std::to_string(out[i]) + ", expected a finite value >= 0");
  return out;
}

namespace {
std::vector<std::string> pidSignalNames(int n) {
  std::vector<std::string> names;
  for (const char* base : {"e_", "integral_", "dq_hat_", "tau_"})
    for (int i = 1; i <= n; ++i) names.push_back(base + std::to_string(i));
  return names;
}
}  // namespace

template <int N>
PidControllerT<N>::PidControllerT(const Vec<N>& alpha_hat, const PidGains& gains)
    : alloc_(alpha_hat, gains.p_max, gains.rate_limit),
      filter_(int(alpha_hat.size()), gains.velocity_cutoff_hz),
      signals_(pidSignalNames(int(alpha_hat.size()))) {
  const int n = int(alpha_hat.size());
  kp_ = broadcastGain(gains.kp, n, "pid kp");
  ki_ = broadcastGain(gains.ki, n, "pid ki");
  kd_ = broadcastGain(gains.kd, n, "pid kd");
  integral_ = tau_ = e_ = de_ = Vec<N>::Zero(n);
}

template <int N>
void PidControllerT<N>::reset(const MeasurementT<N>& m) {
  filter_.reset(m.q, m.has_dq ? &m.dq : nullptr);
  integral_.setZero();
  tau_.setZero();
  alloc_.zero();
  fault_ = ControllerFault::Ok;
  signals_.clear();
}

// Thesis section 5.3: PID per segment, output torque -> pressure.
template <int N>
const Vec<N>& PidControllerT<N>::step(double dt, const MeasurementT<N>& m,
                                      const ReferenceT<N>& r) {
  fault_ = checkControllerInputs(dt, m, r);
  if (fault_ != ControllerFault::Ok) {
    tau_.setZero();
    return alloc_.zero();
  }
  const Vec<N>& dq_hat = m.has_dq ? m.dq : filter_.update(dt, m.q);
  if (m.has_dq) filter_.reset(m.q, &m.dq);
  e_ = r.q - m.q;
  de_ = r.dq - dq_hat;
  tau_ = kp_.cwiseProduct(e_) + ki_.cwiseProduct(integral_) + kd_.cwiseProduct(de_);
  const Vec<N>& p = alloc_.allocate(tau_, dt);
  // Conditional integration: hold where more integral would only deepen the clipping.
  for (Eigen::Index i = 0; i < e_.size(); ++i)
    if (!alloc_.blocks(i, e_[i])) integral_[i] += e_[i] * dt;
  const int n = int(e_.size());
  signals_.set(0, e_);
  signals_.set(n, integral_);
  signals_.set(2 * n, dq_hat);
  signals_.set(3 * n, tau_);
  return p;
}

template class PidControllerT<2>;
template class PidControllerT<Dynamic>;

}  // namespace softgrip
