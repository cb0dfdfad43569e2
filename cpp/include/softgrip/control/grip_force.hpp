// The grip-force law's squeeze target (docs/control.md, "A grip-force law"): how hard each pad
// must press on the object, from what the fingers feel, never from the object itself.
//
// The fingers carry the object by friction: with the load L [N] they feel at their tips (the
// sum of the tip forces their statics give from the measured pressures and angles: the
// object's weight, its inertia and any force on the tips) and a lower bound mu of the pads'
// friction, each pad must press with at least
//     need = (L + (L / g) |a_ref|) / (2 mu)        [N]
// (L / g bounds the mass from above, a_ref is the locked path's acceleration). A told bound
// F_d on a sudden force on the tips adds the reserve max(0, F_d - (L - L_0)) to L (L_0: the
// least load felt since the hold began (read once the filter has settled), the object's own weight; a force already felt is
// part of L and needs no reserve): a step of load bends the fingers open faster than the
// valves can follow, so its squeeze must be there before it comes. The squeeze must stay in
// the band [1, 1.5] x margin x need; the law aims at aim x margin x need (aim = 1.2, inside
// the band, so that the plant's ripple about the target, -5 % to +13 % on the chapter-7 path,
// stays in it), clipped to [force_min, force_max]: force_max is the
// configured gentlest-grip bound (soft grippers hold fragile things), force_min keeps contact
// before any load is felt. A told mass m_0 gives the prior need m_0 (g + |a_ref|) / (2 mu),
// which fades out with prior_fade_time once holding starts: it carries the object while the
// felt load builds up, and the felt load then replaces it.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

struct GripForceSettings {
  double friction_min = 0.5;      ///< lower bound of the pads' Coulomb coefficient (told, not read)
  double object_mass = 0.0;       ///< [kg] told mass: the prior need while the load builds up; 0: none
  double margin = 1.5;            ///< safety factor s >= 1 on the need: the squeeze's floor
  double aim = 1.2;               ///< the target is aim x margin x need, aim in [1, 1.5]
  double force_min = 0.05;        ///< [N] squeeze floor (contact before any load is felt)
  double force_max = 2.0;         ///< [N] the largest squeeze the law asks for
  double load_filter_time = 0.02; ///< [s] time constant of the felt load's low-pass
  double prior_fade_time = 0.5;   ///< [s] the told mass's prior fades out with this time constant
  double gravity = 9.81;          ///< [m/s^2]
  double disturbance_max = 0.0;   ///< [N] told bound of a sudden force on the tips (all together)

  /// @throw std::invalid_argument naming the first bad field.
  void validate() const {
    auto need = [](bool ok, const char* what, double v, const char* bound) {
      if (!ok || !std::isfinite(v))
        throw std::invalid_argument(std::string("grip force: ") + what + " = " + std::to_string(v) +
                                    ", expected " + bound);
    };
    need(friction_min > 0.0, "friction_min", friction_min, "a coefficient > 0");
    need(object_mass >= 0.0, "object_mass", object_mass, ">= 0 kg");
    need(margin >= 1.0, "grip_margin", margin, ">= 1");
    need(aim >= 1.0 && aim <= 1.5, "grip_aim", aim, "within [1, 1.5]");
    need(force_min >= 0.0, "grip_force_min", force_min, ">= 0 N");
    need(force_max >= force_min, "grip_force_max", force_max, ">= grip_force_min");
    need(load_filter_time > 0.0, "load_filter_time", load_filter_time, "> 0 s");
    need(prior_fade_time > 0.0, "prior_fade_time", prior_fade_time, "> 0 s");
    need(gravity > 0.0, "gravity", gravity, "> 0 m/s^2");
    need(disturbance_max >= 0.0, "disturbance_max", disturbance_max, ">= 0 N");
  }
};

class GripForceLaw {
 public:
  explicit GripForceLaw(const GripForceSettings& s = GripForceSettings()) : s_(s) { s_.validate(); }

  void reset() {
    load_.setZero();
    held_time_ = need_ = 0.0;
    least_load_ = std::numeric_limits<double>::infinity();
    target_ = s_.force_min;
  }

  /// One period: the load the pads' friction carries [N] (gripper frame: the felt load across
  /// the grasp axis), the locked path's acceleration [m/s^2]. Returns the squeeze per pad [N].
  double update(double dt, const Vec2& felt, const Vec2& accel) {
    load_ += (1.0 - std::exp(-dt / s_.load_filter_time)) * (felt - load_);
    held_time_ += dt;
    const double a = accel.norm(), L = load_.norm();
    // the least load is read once the filter has settled on the first load (to e^-5)
    if (held_time_ > 5.0 * s_.load_filter_time) least_load_ = std::min(least_load_, L);
    const double felt_already = std::isfinite(least_load_) ? L - least_load_ : 0.0;
    const double reserve = std::max(0.0, s_.disturbance_max - felt_already);
    const double felt_need = (L + L / s_.gravity * a + reserve) / (2.0 * s_.friction_min);
    const double prior = s_.object_mass * (s_.gravity + a) / (2.0 * s_.friction_min) *
                         std::exp(-held_time_ / s_.prior_fade_time);
    need_ = std::max(felt_need, prior);
    target_ = std::clamp(s_.aim * s_.margin * need_, s_.force_min, s_.force_max);
    return target_;
  }

  const Vec2& load() const { return load_; }  ///< filtered felt load [N]
  double need() const { return need_; }        ///< [N] per pad, before the margin
  double target() const { return target_; }    ///< [N] per pad
  const GripForceSettings& settings() const { return s_; }

 private:
  GripForceSettings s_;
  Vec2 load_ = Vec2::Zero();
  double held_time_ = 0.0, need_ = 0.0, target_ = 0.0;
  double least_load_ = std::numeric_limits<double>::infinity();
};

}  // namespace softgrip
