// Filtered derivative of the measured bending angles: the rig has no velocity sensor and the
// flex signal carries noise after its 30 Hz low-pass, so controllers differentiate through a
// critically damped second-order state-variable filter per segment,
//     x'' = w^2 (q - x) - 2 w x',    x ~ q (low-passed), v = x' ~ dq,
// discretised exactly for a measurement that moves linearly between samples (stable and
// non-ringing for every dt; no allocation). Lag of the rate estimate for a slow signal: ~2/w s.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

template <int N>
class VelocityFilterT {
 public:
  VelocityFilterT() = default;
  /// cutoff_hz > 0: corner frequency w = 2 pi cutoff_hz of the filter [Hz], n segments.
  VelocityFilterT(int n, double cutoff_hz)
      : w_(2.0 * M_PI * cutoff_hz), x_(Vec<N>::Zero(n)), v_(Vec<N>::Zero(n)),
        u_(Vec<N>::Zero(n)) {
    if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz))
      throw std::invalid_argument("velocity filter: cutoff_hz = " + std::to_string(cutoff_hz) +
                                  ", expected > 0");
  }

  /// Start at rest on measurement q [rad] (or with rates dq when known).
  void reset(const Vec<N>& q, const Vec<N>* dq = nullptr) {
    x_ = q;
    u_ = q;
    if (dq) v_ = *dq; else v_.setZero();
  }

  /// Advance by dt [s] with the new measurement q [rad]; returns the rate estimate [rad/s].
  const Vec<N>& update(double dt, const Vec<N>& q) {
    // Exact solution for an input that moves linearly from the previous sample to q over dt
    // (first-order hold): with b = (q - u)/dt the forced solution is z_p = (u - 2b/w + b tau, b)
    // and z(dt) = z_p(dt) + Phi(dt) (z(0) - z_p(0)), where for the double pole at -w
    //   Phi(t) = exp(-w t) [[1 + w t, t], [-w^2 t, 1 - w t]].
    // Exact for ramps, and unlike Tustin it does not ring when dt >> 1/w.
    if (dt != dt_) transition(dt);
    const double p11 = phi_[0], p12 = phi_[1], p21 = phi_[2], p22 = phi_[3];
    for (Eigen::Index i = 0; i < x_.size(); ++i) {
      const double b = (q[i] - u_[i]) / dt;
      const double x0 = x_[i] - (u_[i] - 2.0 * b / w_), v0 = v_[i] - b;
      x_[i] = q[i] - 2.0 * b / w_ + p11 * x0 + p12 * v0;
      v_[i] = b + p21 * x0 + p22 * v0;
    }
    u_ = q;
    return v_;
  }

  const Vec<N>& rate() const { return v_; }
  const Vec<N>& filtered() const { return x_; }
  double cornerRadPerSecond() const { return w_; }

 private:
  // Phi(dt), kept while the period stays the same (an exp per sample otherwise).
  void transition(double dt) {
    const double wt = w_ * dt, e = std::exp(-wt);
    phi_[0] = e * (1.0 + wt);
    phi_[1] = e * dt;
    phi_[2] = -e * w_ * wt;
    phi_[3] = e * (1.0 - wt);
    dt_ = dt;
  }

  double w_ = 2.0 * M_PI * 20.0;
  double dt_ = std::numeric_limits<double>::quiet_NaN();  // the period phi_ is for; NaN: none yet
  double phi_[4] = {0.0, 0.0, 0.0, 0.0};
  Vec<N> x_, v_, u_;
};

}  // namespace softgrip
