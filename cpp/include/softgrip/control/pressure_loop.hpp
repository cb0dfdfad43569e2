// Pressure compensation of a lagging valve. A proportional valve and its chamber behave as a
// first-order lag, p' = (u - p) / T_v (the virtual rig's time_constant; on the rig, a step's
// 63 % time). The controllers' torque laws assume the torque they command is applied at once;
// at 30-50 ms of valve lag it is not, and a loop that must hold an open-loop unstable grasp
// (the held object rolling between two point contacts) loses it. Two ways to shorten the lag
// to T_d < T_v:
//
// Boost (feedback through the measured chamber pressure): u = p_meas + b (p_d - p_meas),
// b = T_v / T_d, gives p' = (b / T_v)(p_d - p) = (p_d - p) / T_d. Robust to a wrong T_v (the
// closed time constant becomes T_d T_v,true / T_v), but it multiplies the pressure sensor's
// noise and the wanted pressure's own noise by b, and against the valve's slew limit the
// boosted error keeps growing: the command chatters between 0 and p_max.
//
// Lead (model inversion through a low-pass, no pressure reading): the wanted pressure is
// filtered by a critically damped second-order low-pass of time constant T_d,
// p_f = p_d / (1 + T_d s)^2, whose rate p_f' is a state of the filter (no numerical
// derivative), and the valve is commanded u = p_f + T_v p_f'. Then the chamber obeys
// p' = (u - p) / T_v = p_f' + (p_f - p) / T_v, i.e. (p - p_f)' = -(p - p_f) / T_v: the chamber
// follows p_f exactly once the start transient is gone, so p = p_d / (1 + T_d s)^2 (a lag of
// 2 T_d instead of T_v). The compensator (1 + T_v s) / (1 + T_d s)^2 has its largest gain,
// about T_v / (2 T_d), near 1 / T_d and falls as 1 / omega above: noise in p_d is amplified in
// that band (attenuated only above T_v / T_d^2). p_f' is clipped to rate_limit when one is
// given (the chamber cannot follow faster, and the lead must not ask it to). A wrong T_v leaves
// p = p_f (1 + T_v s) / (1 + T_v,true s): a lead or lag of their difference only.
//
// With a rate_limit, the command itself (both modes) moves at most rate_limit dt per step,
// from the take-over pressure on (startFrom): the rig's supervisor limits the valve command's
// slope on host time, and a command it clips is one the controller never knows it did not send.
//
// T_v is per chamber: the rig's segments differ (30 and 50 ms), and one lead for both
// over-drives the faster chamber (measured at T_d = 2 ms: the grasp then drops;
// docs/control.md). The command is clipped to [0, p_max] (the valve saturates anyway). A
// chamber with T_v <= T_d (or T_v = 0) gets p_d unchanged in Boost mode.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

enum class PressureLoopMode { Boost, Lead };

template <int N>
class PressureLoopT {
 public:
  /// valve_lag T_v [s] >= 0 per chamber (0: off; one value for all, or one per chamber),
  /// loop_time T_d [s] > 0, n chambers, p_max [bar] > 0, rate_limit [bar/s] > 0 (the slope
  /// the rig's supervisor allows: the command keeps to it, and the lead's p_f' too).
  /// @throw std::invalid_argument naming the bad value.
  PressureLoopT(double valve_lag, double loop_time, int n, double p_max,
                PressureLoopMode mode = PressureLoopMode::Boost,
                double rate_limit = std::numeric_limits<double>::infinity())
      : PressureLoopT(Vec<N>::Constant(n, valve_lag), loop_time, p_max, mode, rate_limit) {}
  PressureLoopT(const Vec<N>& valve_lag, double loop_time, double p_max,
                PressureLoopMode mode = PressureLoopMode::Boost,
                double rate_limit = std::numeric_limits<double>::infinity())
      : mode_(mode), valve_lag_(valve_lag), loop_time_(loop_time), p_max_(p_max), rate_limit_(rate_limit) {
    for (Eigen::Index i = 0; i < valve_lag.size(); ++i)
      if (!(valve_lag[i] >= 0.0) || !std::isfinite(valve_lag[i]))
        throw std::invalid_argument("pressure loop: valve_lag[" + std::to_string(i) + "] = " +
                                    std::to_string(valve_lag[i]) + " s, expected a finite value >= 0");
    if (!(loop_time > 0.0) || !std::isfinite(loop_time))
      throw std::invalid_argument("pressure loop: pressure_loop_time = " + std::to_string(loop_time) +
                                  " s, expected a finite value > 0");
    if (!(rate_limit > 0.0))
      throw std::invalid_argument("pressure loop: rate_limit = " + std::to_string(rate_limit) +
                                  " bar/s, expected a value > 0");
    boost_ = (valve_lag / loop_time).cwiseMax(1.0);
    u_ = z1_ = z2_ = unlimited_ = Vec<N>::Zero(valve_lag.size());
  }
  /// New valve lags [s] (an online estimate), same size; values < 0 or not finite are refused.
  void setValveLag(const Vec<N>& valve_lag) {
    for (Eigen::Index i = 0; i < valve_lag.size(); ++i)
      if (!(valve_lag[i] >= 0.0) || !std::isfinite(valve_lag[i]))
        throw std::invalid_argument("pressure loop: valve_lag[" + std::to_string(i) + "] = " +
                                    std::to_string(valve_lag[i]) + " s, expected a finite value >= 0");
    valve_lag_ = valve_lag;
    boost_ = (valve_lag / loop_time_).cwiseMax(1.0);
  }
  const Vec<N>& valveLag() const { return valve_lag_; }
  /// True when the loop acts (a valve lag longer than the loop time).
  bool enabled() const { return boost_.maxCoeff() > 1.0; }
  /// True when the loop reads the measured chamber pressures (Boost mode, enabled).
  bool readsPressures() const { return enabled() && mode_ == PressureLoopMode::Boost; }
  const Vec<N>& boost() const { return boost_; }
  PressureLoopMode mode() const { return mode_; }
  /// Lead mode: start the filter at rest at the chamber pressures p0 [bar].
  void reset(const Vec<N>& p0) { z1_ = z2_ = p0; started_ = true; }
  /// Take over chambers at p0 [bar]: the filter starts at rest there and the command's slope
  /// limit runs from p0 (clipped to [0, p_max]), as the rig supervisor's does.
  void startFrom(const Vec<N>& p0) {
    reset(p0);
    u_ = p0.cwiseMax(0.0).cwiseMin(p_max_);
    have_u_ = true;
  }
  void clear() { started_ = have_u_ = false; }
  /// The valve command for the wanted pressures p_d given the measured chamber pressures [bar]
  /// (Boost) or the step dt [s] (Lead; the filter starts at the first p_d unless reset()).
  const Vec<N>& command(double dt, const Vec<N>& p_d, const Vec<N>& p_meas) {
    if (mode_ == PressureLoopMode::Boost) {
      unlimited_ = p_meas + boost_.cwiseProduct(p_d - p_meas);
      return limitSlope(dt, unlimited_);
    }
    if (!started_) reset(p_d);
    // Exact step of z1' = (p_d - z1)/T_d (p_d held over dt); z2' = (z1 - z2)/T_d is p_f', clipped
    // to the slew limit; the command uses this step's p_f and p_f', then z2 moves on (Euler,
    // stable for dt < 2 T_d; at 1 kHz and T_d = 10 ms its error is dt/(2 T_d) = 5 % of a step).
    const double a = -std::expm1(-dt / loop_time_);
    for (Eigen::Index i = 0; i < z1_.size(); ++i) {
      z1_[i] += a * (p_d[i] - z1_[i]);
      const double rate = std::clamp((z1_[i] - z2_[i]) / loop_time_, -rate_limit_, rate_limit_);
      unlimited_[i] = z2_[i] + valve_lag_[i] * rate;
      z2_[i] += dt * rate;
    }
    return limitSlope(dt, unlimited_);
  }

 private:
  PressureLoopMode mode_;
  Vec<N> valve_lag_;
  double loop_time_, p_max_, rate_limit_;
  Vec<N> boost_;
  // The command within [0, p_max] and, with a finite rate_limit, within rate_limit dt of the
  // last command: the valve command the rig's supervisor would otherwise clip behind the
  // controller's back.
  const Vec<N>& limitSlope(double dt, const Vec<N>& u) {
    const double step = have_u_ && std::isfinite(rate_limit_) ? rate_limit_ * dt
                                                             : std::numeric_limits<double>::infinity();
    for (Eigen::Index i = 0; i < u.size(); ++i)
      u_[i] = std::clamp(std::clamp(u[i], u_[i] - step, u_[i] + step), 0.0, p_max_);
    have_u_ = true;
    return u_;
  }

  bool started_ = false, have_u_ = false;
  Vec<N> u_, z1_, z2_, unlimited_;  // unlimited_: the command before limitSlope
};

}  // namespace softgrip
