// Fixed-step classical Runge-Kutta (RK4) for the finger state (q, dq), inputs held over the
// step (zero-order hold, as a 1 kHz controller applies them). No allocation in a step: the
// stage buffers live in the integrator.
#pragma once

#include "softgrip/model/dynamics.hpp"

namespace softgrip {

template <int N>
struct FingerStateT {
  Vec<N> q, dq;  ///< bending angles [rad] and their rates [rad/s]
};

/// Tip force that does not depend on the tip state.
struct ConstantTipForce {
  Vec2 f = Vec2::Zero();
  Vec2 operator()(const Vec2& /*tip*/, const Vec2& /*tip_velocity*/) const { return f; }
};

template <int N>
class Rk4T {
 public:
  Rk4T() = default;
  explicit Rk4T(int n) { resize(n); }
  void resize(int n) {
    for (auto* v : {&q_, &dq_, &k1q_, &k1v_, &k2q_, &k2v_, &k3q_, &k3v_, &k4q_, &k4v_})
      v->setZero(n);
  }

  /// Advance x by dt [s] under pressures p [bar] and tip force field `force` (see
  /// forwardDynamicsWithForce). Uses `data` as the model workspace.
  template <class TipForce>
  void stepWithForce(const FingerModelT<N>& model, FingerDataT<N>& data, FingerStateT<N>& x,
            const Vec<N>& p, TipForce&& force, double dt) {
    k1q_ = x.dq;
    k1v_ = forwardDynamicsWithForce(model, data, x.q, x.dq, p, force);
    q_ = x.q + 0.5 * dt * k1q_;
    dq_ = x.dq + 0.5 * dt * k1v_;
    k2q_ = dq_;
    k2v_ = forwardDynamicsWithForce(model, data, q_, dq_, p, force);
    q_ = x.q + 0.5 * dt * k2q_;
    dq_ = x.dq + 0.5 * dt * k2v_;
    k3q_ = dq_;
    k3v_ = forwardDynamicsWithForce(model, data, q_, dq_, p, force);
    q_ = x.q + dt * k3q_;
    dq_ = x.dq + dt * k3v_;
    k4q_ = dq_;
    k4v_ = forwardDynamicsWithForce(model, data, q_, dq_, p, force);
    x.q += (dt / 6.0) * (k1q_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_);
    x.dq += (dt / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  }

  /// Constant tip force f_ext [N] in the base frame.
  void step(const FingerModelT<N>& model, FingerDataT<N>& data, FingerStateT<N>& x,
            const Vec<N>& p, const Vec2& f_ext, double dt) {
    stepWithForce(model, data, x, p, ConstantTipForce{f_ext}, dt);
  }

 private:
  Vec<N> q_, dq_, k1q_, k1v_, k2q_, k2v_, k3q_, k3v_, k4q_, k4v_;
};

using Rk4 = Rk4T<Dynamic>;
using Rk42 = Rk4T<2>;

}  // namespace softgrip
