// The virtual gripping spring of the blind grasp (thesis chapter 7, eq. 6-63): an imaginary
// spring of stiffness K_s between the two fingertips,
//   f_i = (-1)^(i+1) K_s (x2 - x1, y2 - y1),   i = 1, 2,
// so f_1 = K_s (x2 - x1) pulls tip 1 towards tip 2 and f_2 = -f_1 pulls tip 2 towards tip 1.
// In shaped coordinates it is the shaped force T_E = -K_s X_E (X_E = x1 - x2), and it adds
// nothing to the locked force (f_1 + f_2 = 0): the spring squeezes, it does not move the object.
//
// The rule for K_s. Held between two tips w apart, the object presses on each with the normal
// force N = K_s w (the tips rest on its faces; the shaped error along the grasp axis is then
// zero, so the spring is the only squeeze). Friction on two contacts holds the weight m g with
// a safety factor s when 2 mu N >= s m g, so
//   K_s = s m g / (2 mu w)   [N/m].
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

/// K_s [N/m] that holds an object of max_object_mass [kg] by friction (coefficient mu > 0) on
/// two contacts grasp_width [m] apart, with safety_factor >= 1, gravity [m/s^2] > 0.
/// @throw std::invalid_argument naming the offending argument.
inline double grippingSpringStiffness(double max_object_mass, double friction_coefficient,
                                      double grasp_width, double safety_factor = 2.0,
                                      double gravity = 9.81) {
  auto require = [](bool ok, const char* what, double v, const char* need) {
    if (!ok || !std::isfinite(v))
      throw std::invalid_argument(std::string("gripping spring: ") + what + " = " +
                                  std::to_string(v) + ", expected " + need);
  };
  require(max_object_mass >= 0.0, "max_object_mass", max_object_mass, "a finite value >= 0 kg");
  require(friction_coefficient > 0.0, "friction_coefficient", friction_coefficient, "a finite value > 0");
  require(grasp_width > 0.0, "grasp_width", grasp_width, "a finite value > 0 m");
  require(safety_factor >= 1.0, "safety_factor", safety_factor, "a finite value >= 1");
  require(gravity > 0.0, "gravity", gravity, "a finite value > 0 m/s^2");
  return safety_factor * max_object_mass * gravity / (2.0 * friction_coefficient * grasp_width);
}

/// Eq. 6-63: the spring's forces on tip 1 and tip 2 [N] (gripper frame, tips [m]).
inline void grippingSpringForces(double K_s, const Vec2& x1, const Vec2& x2, Vec2& f1, Vec2& f2) {
  f1 = K_s * (x2 - x1);
  f2 = -f1;
}

}  // namespace softgrip
