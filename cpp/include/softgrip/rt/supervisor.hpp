// Safety supervisor, independent of the controller: it owns the last word on every command
// (clamp to [0, p_max], rate limit) and judges every reading (finite, inside its calibrated
// range). It never decides to vent by itself; it reports, and RigLoop vents.
#pragma once

#include <cmath>
#include <cstdio>

#include "softgrip/control/control_period.hpp"
#include "softgrip/io/calibration.hpp"
#include "softgrip/rt/pressure_clamp.hpp"
#include "softgrip/rt/rate_limiter.hpp"

namespace softgrip::rt {

class Supervisor final : public CommandSupervisorT<2> {
 public:
  Supervisor(const io::SegmentCalibration (&seg)[2], double rate_limit_bar_per_s)
      : seg_{seg[0], seg[1]},
        clamp_(Vec2(seg[0].p_max_bar, seg[1].p_max_bar)),
        limiter_(Vec2::Constant(rate_limit_bar_per_s), Vec2::Zero()) {}

  /// Controller output [bar] -> the command actually sent [bar]. Does not allocate.
  const Vec2& command(const Vec2& p, double dt) override { return limiter_(clamp_(p), dt); }
  /// After venting the chambers are at 0 bar: ramp up from there again.
  void vented() { limiter_.reset(Vec2::Zero()); }

  /// Checks a calibrated reading; on a fault writes a message into `why` and returns false.
  bool readingOk(const Vec2& q, const Vec2& p, char* why, std::size_t cap) const {
    for (int i = 0; i < 2; ++i) {
      if (!check(q[i], seg_[i].flex, "flex", "rad", i, why, cap)) return false;
      if (!check(p[i], seg_[i].pressure, "pressure", "bar", i, why, cap)) return false;
    }
    return true;
  }
  long clampedCount() const { return clamp_.clampedCount(); }

 private:
  static bool check(double v, const io::SensorChannel& c, const char* what, const char* unit, int i,
                    char* why, std::size_t cap) {
    if (std::isfinite(v) && v >= c.min && v <= c.max) return true;
    std::snprintf(why, cap, "segment %d %s reading %g %s outside [%g, %g]", i + 1, what, v, unit, c.min, c.max);
    return false;
  }
  io::SegmentCalibration seg_[2];
  PressureClampT<2> clamp_;
  RateLimiterT<2> limiter_;
};

}  // namespace softgrip::rt
