// Safety supervisor, independent of the controller: it owns the last word on every command
// (clamp to [0, p_max], rate limit) and judges every reading (finite, inside its calibrated
// range). It never decides to vent by itself; it reports, and RigLoop vents.
// Templated on the number of segments it guards: N = 2 for one finger, N = 4 for the
// two-finger gripper, Dynamic for a hand of K fingers (segments stacked finger-major), so one
// supervisor judges every finger and a fault on any ends the run.
#pragma once

#include <array>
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
  /// `seg`: the n segments' calibrations in the controller's segment order (n = N, or any
  /// 1..kMaxChannels for N = Dynamic: a hand), finger-major with `per_finger` segments per
  /// finger (messages name the finger when there is more than one).
  SupervisorT(const io::SegmentCalibration* seg, double rate_limit_bar_per_s, int n = N, int per_finger = 2)
      : n_(n), per_finger_(per_finger), clamp_(pMax(seg, n)),
        limiter_(Vec<N>::Constant(n, rate_limit_bar_per_s), Vec<N>::Zero(n)) {
    for (int i = 0; i < n_; ++i) seg_[std::size_t(i)] = seg[i];
  }

  /// Controller output [bar] -> the command actually sent [bar]. Does not allocate.
  const Vec<N>& command(const Vec<N>& p, double dt) override { return limiter_(clamp_(p), dt); }
  /// After venting the chambers are at 0 bar: ramp up from there again.
  void vented() { limiter_.reset(Vec<N>::Zero(n_)); }
  /// Take over chambers already at p [bar] (a grasp in hand): the slope limit runs from p,
  /// clamped to [0, p_max] (not counted as a clamped command), instead of from 0 bar.
  void takeOver(const Vec<N>& p) override {
    Vec<N> from(n_);
    for (int i = 0; i < n_; ++i) from[i] = clampPressure(p[i], clamp_.pMax()[i]);
    limiter_.reset(from);
  }

  /// Checks a calibrated reading (the first n entries of q and p); on a fault writes a
  /// message into `why` and returns false.
  template <class Q, class P>
  bool readingOk(const Q& q, const P& p, char* why, std::size_t cap) const {
    for (int i = 0; i < n_; ++i) {
      if (!check(q[i], seg_[std::size_t(i)].flex, "flex", "rad", i, why, cap)) return false;
      if (!check(p[i], seg_[std::size_t(i)].pressure, "pressure", "bar", i, why, cap)) return false;
    }
    return true;
  }
  long clampedCount() const { return clamp_.clampedCount(); }

 private:
  static Vec<N> pMax(const io::SegmentCalibration* seg, int n) {
    Vec<N> p(n);
    for (int i = 0; i < n; ++i) p[i] = seg[i].p_max_bar;
    return p;
  }
  bool check(double v, const io::SensorChannel& c, const char* what, const char* unit, int i, char* why,
             std::size_t cap) const {
    if (std::isfinite(v) && v >= c.min && v <= c.max) return true;
    if (n_ > per_finger_)  // several fingers: name the finger and the board channel, so it says which one failed
      std::snprintf(why, cap, "finger %d segment %d %s reading %g %s outside [%g, %g] (board channel %d)",
                    i / per_finger_ + 1, i % per_finger_ + 1, what, v, unit, c.min, c.max, c.channel);
    else
      std::snprintf(why, cap, "segment %d %s reading %g %s outside [%g, %g]", i + 1, what, v, unit, c.min, c.max);
    return false;
  }
  int n_, per_finger_;
  std::array<io::SegmentCalibration, io::kMaxChannels> seg_{};
  PressureClampT<N> clamp_;
  RateLimiterT<N> limiter_;
};

/// One finger's supervisor (softgrip-rig's single-finger runs and the --offline twin).
using Supervisor = SupervisorT<2>;

}  // namespace softgrip::rt
