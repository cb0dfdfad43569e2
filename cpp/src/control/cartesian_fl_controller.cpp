#include "softgrip/control/cartesian_fl_controller.hpp"

#include "softgrip/control/cartesian_adaptive_controller.hpp"  // dampedInverseApply
#include "softgrip/control/input_check.hpp"

namespace softgrip {

namespace {
std::vector<std::string> flSignalNames(int n) {
  std::vector<std::string> names = {"x_hat", "y_hat", "ex", "ey"};
  for (int i = 1; i <= n; ++i) names.push_back("tau_" + std::to_string(i));
  names.push_back("tip_from_camera");
  return names;
}
}  // namespace

template <int N>
CartesianFlControllerT<N>::CartesianFlControllerT(const FingerModelT<N>& nominal, const CartesianFlGains& g)
    : model_(nominal), data_(nominal), g_(g), alloc_(nominal.alpha, g.p_max, g.rate_limit),
      filter_(nominal.n(), g.velocity_cutoff_hz), tips_(nominal.n()), signals_(flSignalNames(nominal.n())) {
  model_.validate();
  if (!(g.lambda > 0.0) || !std::isfinite(g.lambda))
    throw std::invalid_argument("cartesian fl lambda: expected a finite value > 0");
  if (!(g.singularity_damping > 0.0))
    throw std::invalid_argument("cartesian fl singularity_damping: expected > 0");
  theta_ = dynamicParameters(model_);
  dqr_ = ddq_ = tau_ = Vec<N>::Zero(model_.n());
}

template <int N>
void CartesianFlControllerT<N>::reset(const MeasurementT<N>& m) {
  filter_.reset(m.q, m.has_dq ? &m.dq : nullptr);
  tips_.reset();
  tau_.setZero();
  e_.setZero();
  de_.setZero();
  alloc_.zero();
  fault_ = ControllerFault::Ok;
  signals_.clear();
}

template <int N>
const Vec<N>& CartesianFlControllerT<N>::step(double dt, const MeasurementT<N>& m, const TipReference& r) {
  fault_ = checkControllerInputs(dt, m, r);
  if (fault_ != ControllerFault::Ok) {
    tau_.setZero();
    return alloc_.zero();
  }
  if (m.has_dq) filter_.reset(m.q, &m.dq); else filter_.update(dt, m.q);
  const Vec<N>& dq = m.has_dq ? m.dq : filter_.rate();
  computeKinematics(model_, data_, m.q);
  computeKinematicsDerivatives(model_, data_, dq);
  const Vec2& x = tips_.update(m, data_.tip, model_.length);
  e_ = x - r.x;
  de_.noalias() = data_.J_tip * dq;
  de_ -= r.dx;
  dampedInverseApply<N>(data_.J_tip, g_.singularity_damping, Vec2(r.dx - g_.lambda * e_), dqr_);
  const Vec2 a = r.ddx - g_.lambda * de_ - data_.dJ_tip * dqr_;
  dampedInverseApply<N>(data_.J_tip, g_.singularity_damping, a, ddq_);
  tau_.noalias() = dynamicRegressor(model_, data_, m.q, dq, dqr_, ddq_) * theta_;
  const Vec<N>& p = alloc_.allocate(tau_, dt);
  const int n = model_.n();
  signals_.set(0, tips_.tip());
  signals_.set(2, e_);
  signals_.set(4, tau_);
  signals_[4 + n] = tips_.hasCamera() ? 1.0 : 0.0;
  return p;
}

template class CartesianFlControllerT<2>;
template class CartesianFlControllerT<Dynamic>;

}  // namespace softgrip
