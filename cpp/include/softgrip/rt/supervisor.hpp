// Safety supervisor, independent of the controller: it owns the last word on every command
// (clamp to [0, p_max], rate limit) and judges every reading (finite, inside its calibrated
// range). It never decides to vent by itself; it reports, and RigLoop vents.
// Templated on the number of segments it guards: N = 2 for one finger, N = 4 for the
// two-finger gripper (segments stacked finger 1 segment 1, segment 2, finger 2 segment 1,
// segment 2), so one supervisor judges both fingers and a fault on either ends the run.
#pragma once

#include <cmath>
#include <cstdio>

#include "softgrip/control/control_period.hpp"
#include "softgrip/io/calibration.hpp"
#include "softgrip/rt/pressure_clamp.hpp"
#include "softgrip/rt/rate_limiter.hpp"

namespace softgrip::rt {

template <int N>
class SupervisorT final : public CommandSupervisorT<N> {
 public:
  /// `seg`: the N segments' calibrations, in the controller's segment order.
  SupervisorT(const io::SegmentCalibration* seg, double rate_limit_bar_per_s)
      : clamp_(pMax(seg)), limiter_(Vec<N>::Constant(rate_limit_bar_per_s), Vec<N>::Zero()) {
    for (int i = 0; i < N; ++i) seg_[i] = seg[i];
  }

  /// Controller output [bar] -> the command actually sent [bar]. Does not allocate.
  const Vec<N>& command(const Vec<N>& p, double dt) override { return limiter_(clamp_(p), dt); }
  /// After venting the chambers are at 0 bar: ramp up from there again.
  void vented() { limiter_.reset(Vec<N>::Zero()); }
  /// Take over chambers already at p [bar] (a grasp in hand): the slope limit runs from p,
  /// clamped to [0, p_max] (not counted as a clamped command), instead of from 0 bar.
  void startFrom(const Vec<N>& p) {
    Vec<N> from;
    for (int i = 0; i < N; ++i) from[i] = clampPressure(p[i], clamp_.pMax()[i]);
    limiter_.reset(from);
  }

  /// Checks a calibrated reading; on a fault writes a message into `why` and returns false.
  bool readingOk(const Vec<N>& q, const Vec<N>& p, char* why, std::size_t cap) const {
    for (int i = 0; i < N; ++i) {
      if (!check(q[i], seg_[i].flex, "flex", "rad", i, why, cap)) return false;
      if (!check(p[i], seg_[i].pressure, "pressure", "bar", i, why, cap)) return false;
    }
    return true;
  }
  long clampedCount() const { return clamp_.clampedCount(); }

 private:
  static Vec<N> pMax(const io::SegmentCalibration* seg) {
    Vec<N> p;
    for (int i = 0; i < N; ++i) p[i] = seg[i].p_max_bar;
    return p;
  }
  static bool check(double v, const io::SensorChannel& c, const char* what, const char* unit, int i,
                    char* why, std::size_t cap) {
    if (std::isfinite(v) && v >= c.min && v <= c.max) return true;
    if (N == 4)  // the gripper: name the finger and the board channel, so it says which one failed
      std::snprintf(why, cap, "finger %d segment %d %s reading %g %s outside [%g, %g] (board channel %d)", i / 2 + 1,
                    i % 2 + 1, what, v, unit, c.min, c.max, c.channel);
    else
      std::snprintf(why, cap, "segment %d %s reading %g %s outside [%g, %g]", i + 1, what, v, unit, c.min, c.max);
    return false;
  }
  io::SegmentCalibration seg_[N];
  PressureClampT<N> clamp_;
  RateLimiterT<N> limiter_;
};

/// One finger's supervisor (softgrip-rig's single-finger runs and the --offline twin).
using Supervisor = SupervisorT<2>;

}  // namespace softgrip::rt
