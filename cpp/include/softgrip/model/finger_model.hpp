// FingerModelT: what never changes during a run (docs/conventions.md section 4, thesis Table 3.2).
// Validated on construction; every algorithm takes it by const reference together with a
// FingerDataT workspace (the Pinocchio Model/Data split).
#pragma once

#include <stdexcept>
#include <string>

#include "softgrip/core/types.hpp"

namespace softgrip {

/// Thrown for a parameter that is not physical; the message names the parameter and index.
class InvalidParameter : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parameters of an n-segment PCC finger, SI units (pressure in bar).
///   length    L_i  [m]        > 0
///   mass      mu_i [kg]       > 0   (point mass at the centre of mass of the arc)
///   stiffness K_i  [N m/rad]  >= 0
///   damping   D_i  [N m s/rad]>= 0
///   alpha     a_i  [N m/bar]  >= 0  (chamber pressure -> bending torque)
///   gravity   g    [m/s^2]    in the finger base frame (y along the unbent finger)
template <int N>
struct FingerModelT {
  Vec<N> length, mass, stiffness, damping, alpha;
  Vec2 gravity = Vec2(0.0, 9.81);

  FingerModelT() = default;
  /// @throw InvalidParameter when a vector has the wrong size or a value is not physical.
  FingerModelT(const Vec<N>& length, const Vec<N>& mass, const Vec<N>& stiffness,
               const Vec<N>& damping, const Vec<N>& alpha, const Vec2& gravity = Vec2(0.0, 9.81))
      : length(length), mass(mass), stiffness(stiffness), damping(damping), alpha(alpha),
        gravity(gravity) {
    validate();
  }

  int n() const { return static_cast<int>(length.size()); }

  /// The thesis finger, Table 3.2: segment 1 (upper, at the base) and 2 (lower, at the tip).
  static FingerModelT thesis();

  /// @throw InvalidParameter naming the first offending parameter, e.g. "mass[1] = -0.02 ...".
  void validate() const;

  /// The same model with another compile-time size (e.g. Dynamic -> 2 for the fast path).
  /// @throw InvalidParameter when the run-time size does not fit M.
  template <int M>
  FingerModelT<M> cast() const {
    if (M != Dynamic && M != n())
      throw InvalidParameter("FingerModel: cannot cast a " + std::to_string(n()) +
                             "-segment model to " + std::to_string(M) + " segments");
    FingerModelT<M> out;
    out.length = length;
    out.mass = mass;
    out.stiffness = stiffness;
    out.damping = damping;
    out.alpha = alpha;
    out.gravity = gravity;
    return out;
  }
};

using FingerModel = FingerModelT<Dynamic>;
using FingerModel2 = FingerModelT<2>;

extern template struct FingerModelT<2>;
extern template struct FingerModelT<Dynamic>;

}  // namespace softgrip
