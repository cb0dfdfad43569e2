// Torque-to-pressure allocation shared by every bending-angle controller: the actuators are
// unidirectional chambers, so a commanded torque tau_i [N m] becomes p_i = tau_i / alpha_hat_i
// [bar] clipped to [0, p_max] (eq. 3-19: tau = alpha .* p). The controller needs to know
// which way each segment was clipped to stop its integrators and adaptation laws from
// winding up.
//
// Optionally the command's slope is limited too (|p_k - p_{k-1}| <= rate_limit * dt), the
// same limit the rig's safety supervisor applies (rt/rate_limiter.hpp). A rate bound that
// binds counts as clipping: when the supervisor, not the controller, held the command back,
// the controller's adaptation laws kept integrating torque that was never applied (the
// tip-force estimate wound up during every start from rest; docs/control.md).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

/// Which bound a segment's command hit in the last allocation.
enum class Saturation : signed char { Low = -1, None = 0, High = 1 };

template <int N>
class PressureAllocationT {
 public:
  PressureAllocationT() = default;
  /// alpha_hat [N m/bar] > 0 per segment, p_max [bar] > 0, rate_limit [bar/s] > 0
  /// (infinity: no slope limit).
  /// @throw std::invalid_argument naming the offending value.
  PressureAllocationT(const Vec<N>& alpha_hat, double p_max,
                      double rate_limit = std::numeric_limits<double>::infinity())
      : alpha_(alpha_hat), p_max_(p_max), rate_limit_(rate_limit),
        p_(Vec<N>::Zero(alpha_hat.size())) {
    for (Eigen::Index i = 0; i < alpha_.size(); ++i)
      if (!(alpha_[i] > 0.0) || !std::isfinite(alpha_[i]))
        throw std::invalid_argument("pressure allocation: alpha_hat[" + std::to_string(i) +
                                    "] = " + std::to_string(alpha_[i]) + ", expected > 0");
    if (!(p_max > 0.0) || !std::isfinite(p_max))
      throw std::invalid_argument("pressure allocation: p_max = " + std::to_string(p_max) +
                                  " bar, expected > 0");
    if (!(rate_limit > 0.0))
      throw std::invalid_argument("pressure allocation: rate_limit = " +
                                  std::to_string(rate_limit) + " bar/s, expected > 0");
    if (alpha_.size() > kMaxSegments)
      throw std::invalid_argument("pressure allocation: at most " + std::to_string(kMaxSegments) +
                                  " segments");
    sat_.fill(Saturation::None);
  }

  /// p = clip(tau ./ alpha_hat, lo, hi) [bar] with lo = 0, hi = p_max, narrowed with a rate
  /// limit to [p_prev - rate_limit dt, p_prev + rate_limit dt] (dt [s], unused without one);
  /// records the saturation of each segment.
  const Vec<N>& allocate(const Vec<N>& tau, double dt = 0.0) {
    const double step = std::isfinite(rate_limit_) ? rate_limit_ * dt
                                                   : std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < p_.size(); ++i) {
      const double p = tau[i] / alpha_[i];
      const double lo = std::max(0.0, p_[i] - step), hi = std::min(p_max_, p_[i] + step);
      if (p <= lo) {
        p_[i] = lo;
        sat_[std::size_t(i)] = p < lo ? Saturation::Low : Saturation::None;
      } else if (p >= hi) {
        p_[i] = hi;
        sat_[std::size_t(i)] = p > hi ? Saturation::High : Saturation::None;
      } else {
        p_[i] = p;
        sat_[std::size_t(i)] = Saturation::None;
      }
    }
    return p_;
  }

  /// New gains alpha_hat [N m/bar] (an adaptive controller's estimate; the caller keeps them
  /// > 0, e.g. by projection). Same size as before: no allocation.
  void setAlpha(const Vec<N>& alpha_hat) { alpha_ = alpha_hat; }

  /// All-zero command (venting), clears the saturation flags; a rate-limited command ramps
  /// up from 0 again, as the supervisor's does after a vent.
  const Vec<N>& zero() {
    p_.setZero();
    sat_.fill(Saturation::None);
    return p_;
  }

  /// Start the slope limit from the command p [bar] a running plant is already under
  /// (clipped to [0, p_max]), instead of ramping up from 0: taking over a grasp already made.
  const Vec<N>& startFrom(const Vec<N>& p) {
    p_ = p.cwiseMax(0.0).cwiseMin(p_max_);
    sat_.fill(Saturation::None);
    return p_;
  }

  /// True when pushing segment i further in the direction `sign` (+1: more torque) would
  /// only deepen the clipping: the condition under which integrators must hold.
  bool blocks(Eigen::Index i, double sign) const {
    const Saturation s = sat_[std::size_t(i)];
    return (s == Saturation::High && sign > 0.0) || (s == Saturation::Low && sign < 0.0);
  }

  Saturation saturation(Eigen::Index i) const { return sat_[std::size_t(i)]; }
  const Vec<N>& command() const { return p_; }
  const Vec<N>& alpha() const { return alpha_; }
  double pMax() const { return p_max_; }
  double rateLimit() const { return rate_limit_; }

 private:
  static constexpr int kMaxSegments = 16;  // fixed storage for the flags (no allocation)
  Vec<N> alpha_;
  double p_max_ = 2.0;
  double rate_limit_ = std::numeric_limits<double>::infinity();  // [bar/s]
  Vec<N> p_;
  std::array<Saturation, kMaxSegments> sat_{};
};

}  // namespace softgrip
