// Pressure feedback around a lagging valve. A proportional valve and its chamber behave as a
// first-order lag, p' = (u - p) / T_v (the virtual rig's time_constant; on the rig, a step's
// 63 % time). Commanding u = p_meas + b (p_d - p_meas) with b = T_v / T_d makes the chamber
// follow the wanted pressure p_d with the shorter time constant T_d:
//   p' = (b / T_v)(p_d - p) = (p_d - p) / T_d.
// The controllers' torque laws assume the torque they command is applied at once; at 30-50 ms
// of valve lag it is not, and a loop that must hold an open-loop unstable grasp (the held
// object rolling between two point contacts) loses it. The boost uses the measured chamber
// pressure (the rig has a pressure sensor per chamber), so it needs T_v only roughly: a wrong
// T_v changes the closed time constant to T_d T_v,true / T_v, still faster than T_v,true.
// b = max(1, T_v / T_d): with no lag (T_v = 0) the command is p_d itself. The command is then
// clipped to [0, p_max], which bounds the boost in a large step (the valve saturates anyway).
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

template <int N>
class PressureLoopT {
 public:
  /// valve_lag T_v [s] >= 0 (0: off), loop_time T_d [s] > 0, n chambers, p_max [bar] > 0.
  /// @throw std::invalid_argument naming the bad value.
  PressureLoopT(double valve_lag, double loop_time, int n, double p_max)
      : boost_(valve_lag > 0.0 ? std::max(1.0, valve_lag / loop_time) : 1.0), p_max_(p_max) {
    if (!(valve_lag >= 0.0) || !std::isfinite(valve_lag))
      throw std::invalid_argument("pressure loop: valve_lag = " + std::to_string(valve_lag) +
                                  " s, expected a finite value >= 0");
    if (!(loop_time > 0.0) || !std::isfinite(loop_time))
      throw std::invalid_argument("pressure loop: pressure_loop_time = " + std::to_string(loop_time) +
                                  " s, expected a finite value > 0");
    u_ = Vec<N>::Zero(n);
  }
  /// True when the boost acts (a valve lag longer than the loop time).
  bool enabled() const { return boost_ > 1.0; }
  double boost() const { return boost_; }
  /// The valve command for the wanted pressures p_d given the measured chamber pressures [bar].
  const Vec<N>& command(const Vec<N>& p_d, const Vec<N>& p_meas) {
    u_ = (p_meas + boost_ * (p_d - p_meas)).cwiseMax(0.0).cwiseMin(p_max_);
    return u_;
  }

 private:
  double boost_, p_max_;
  Vec<N> u_;
};

}  // namespace softgrip
