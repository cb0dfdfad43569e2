// Online estimate of each chamber's valve lag T_v from the controller's own commands and the
// measured chamber pressures. Over one control period dt the valve holds the command u_k and
// the chamber obeys T_v p' = u - p (pressure_loop.hpp), so exactly
//     p_{k+1} - p_k = a (u_k - p_k),   a = 1 - exp(-dt / T_v).
// a is estimated by instrumental variables, with exponential forgetting towards a prior a_0
// worth `prior_weight` [bar^2] of excitation. Plain least squares of y = p_{k+1} - p_k on
// x = u_k - p_k is biased: the pressure noise n_k enters x and y with the same sign, adding
// sigma^2 / E[x^2] to a, and a ~ dt / T_v is small (0.02 at 1 kHz and 50 ms), so at 5 mbar of
// noise and |u - p| ~ 40 mbar the estimated lag halves (and a lead built on it shrinks x
// further: it runs away). The instrument z_k = u_k - p^_k uses the model's own pressure
// p^_{k+1} = p^_k + a (u_k - p^_k), driven by the commands only, so it is free of the
// measurement noise:  Szx += z x,  Szy += z y  (each leaking towards its prior at
// `forgetting` 1/s), a = Szy / Szx, T_v = -dt / log(1 - a). Samples where the chamber moved at
// the valve's slew limit (model step a max(|z|, |x|) >= 0.8 slew_limit dt) follow the slew,
// not the lag, and are left out; the model pressure is slew-limited like the valve. The
// estimate is kept in [T_0 / 5, 5 T_0] (a projection, like the parameter box). (At 1 kHz and |u - p| ~ 50 mbar a second of motion adds ~2.5 bar^2: a prior of
// 1 bar^2 is outweighed in well under a second.)
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

template <int N>
class ValveLagEstimatorT {
 public:
  ValveLagEstimatorT() = default;
  /// lag0: prior T_v [s] > 0 per chamber; prior_weight [bar^2] > 0; forgetting [1/s] >= 0;
  /// slew_limit [bar/s] > 0 (infinity: none). @throw std::invalid_argument naming the value.
  ValveLagEstimatorT(const Vec<N>& lag0, double prior_weight, double forgetting, double slew_limit)
      : lag0_(lag0), prior_weight_(prior_weight), forgetting_(forgetting), slew_limit_(slew_limit) {
    for (Eigen::Index i = 0; i < lag0.size(); ++i)
      if (!(lag0[i] > 0.0) || !std::isfinite(lag0[i]))
        throw std::invalid_argument("valve lag estimator: valve_lag[" + std::to_string(i) + "] = " +
                                    std::to_string(lag0[i]) + " s, expected a finite value > 0");
    if (!(prior_weight > 0.0) || !std::isfinite(prior_weight))
      throw std::invalid_argument("valve lag estimator: prior_weight = " + std::to_string(prior_weight) +
                                  ", expected a finite value > 0");
    if (!(forgetting >= 0.0) || !std::isfinite(forgetting))
      throw std::invalid_argument("valve lag estimator: forgetting = " + std::to_string(forgetting) +
                                  " 1/s, expected a finite value >= 0");
    if (!(slew_limit > 0.0))
      throw std::invalid_argument("valve lag estimator: slew_limit = " + std::to_string(slew_limit) +
                                  " bar/s, expected > 0");
    lag_ = lag0_;
    szx_ = szy_ = p_model_ = a0_ = a_ = a_lo_ = a_hi_ = Vec<N>::Zero(lag0.size());  // sized here: update() must not allocate
    dt0_ = 0.0;
  }

  /// Back to the prior (the sums are rebuilt for the first period's dt).
  void reset() { lag_ = lag0_; dt0_ = 0.0; }
  /// The model pressure starts at the measured one (call before the first update).
  void start(const Vec<N>& p) { p_model_ = p; }

  /// One period: the valve held u [bar] for dt [s] while the chamber went from p_prev to p_now
  /// [bar]. Returns the updated lags [s].
  const Vec<N>& update(double dt, const Vec<N>& u, const Vec<N>& p_prev, const Vec<N>& p_now) {
    if (dt0_ != dt) restart(dt);  // the prior's slope a_0 depends on dt
    for (Eigen::Index i = 0; i < lag_.size(); ++i) {
      const double x = u[i] - p_prev[i], y = p_now[i] - p_prev[i], z = u[i] - p_model_[i];
      const double leak = forgetting_ * dt;
      szx_[i] -= leak * (szx_[i] - prior_weight_);
      szy_[i] -= leak * (szy_[i] - prior_weight_ * a0_[i]);
      const double a_now = a_[i], max_step = slew_limit_ * dt;
      p_model_[i] += std::clamp(a_now * z, -max_step, max_step);
      // At the slew limit by the model's step on the instrument or on the measured gap, with
      // the faster of the current and the start lag (an estimate that has run slow must not
      // hide the slew and let it bias itself further); not by the measured step y (selecting
      // on the noisy y would bias a down).
      if (!std::isfinite(x) || !std::isfinite(y) ||
          std::max(std::abs(z), std::abs(x)) * std::max(a_now, a0_[i]) >= 0.8 * max_step)
        continue;
      szx_[i] += z * x;
      szy_[i] += z * y;
      if (!(szx_[i] > 0.0)) continue;
      a_[i] = std::clamp(szy_[i] / szx_[i], a_lo_[i], a_hi_[i]);
      lag_[i] = -dt / std::log1p(-a_[i]);
    }
    return lag_;
  }

  const Vec<N>& lag() const { return lag_; }

 private:
  void restart(double dt) {
    dt0_ = dt;
    for (Eigen::Index i = 0; i < lag0_.size(); ++i) {
      a0_[i] = -std::expm1(-dt / lag0_[i]);
      a_lo_[i] = -std::expm1(-dt / (kBox * lag0_[i]));  // the slowest lag allowed
      a_hi_[i] = -std::expm1(-dt * kBox / lag0_[i]);    // the fastest
    }
    a_ = a0_;
    szx_.setConstant(prior_weight_);
    szy_ = prior_weight_ * a0_;
    lag_ = lag0_;
  }

  static constexpr double kBox = 5.0;  // the estimate stays in [lag0 / 5, 5 lag0]
  Vec<N> lag0_, lag_, a0_, a_, a_lo_, a_hi_, szx_, szy_, p_model_;  // a_: the current slope
  double prior_weight_ = 1.0, forgetting_ = 0.0, slew_limit_ = 1.0, dt0_ = 0.0;
};

}  // namespace softgrip
