// Two-finger gripper references (thesis chapter 7): a locked path x_L(t) (the tips' midpoint,
// where the held object goes) and a shaped x_E(t) (tip 1 minus tip 2: grasp width and tilt), in
// the gripper frame [m]. Each is a two-column curve of reference.hpp (sinusoid, smooth step,
// spline; column 0 x, column 1 y) with analytic derivatives, as the fingertip references are;
// what makes the pair a gripper reference is its type, GripperReference, which no
// single-finger controller accepts.
//   thesisGraspReference(): x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm, x_E = (20, 0) mm
//   (eqs. 6-64, 6-65). Its finger-1 tip leaves the 2 bar workspace of the thesis finger
//   (softgrip.grasp_workspace reports where); it is reachable from 3 bar.
#pragma once

#include <memory>

#include "softgrip/control/reference.hpp"

namespace softgrip {

class GraspReferenceGenerator {
 public:
  virtual ~GraspReferenceGenerator() = default;
  /// x_L, x_E and their derivatives at time t [s] into out. Must not allocate.
  virtual void evaluate(double t, GripperReference& out) const = 0;
  GripperReference at(double t) const {
    GripperReference r;
    evaluate(t, r);
    return r;
  }
};

/// The locked and the shaped system each following a two-column curve (x, y) [m].
class GraspCurveReference final : public GraspReferenceGenerator {
 public:
  /// @throw std::invalid_argument when a curve is null or has other than 2 columns.
  GraspCurveReference(std::shared_ptr<const ReferenceGeneratorT<2>> locked,
                      std::shared_ptr<const ReferenceGeneratorT<2>> shaped);
  void evaluate(double t, GripperReference& out) const override;

 private:
  std::shared_ptr<const ReferenceGeneratorT<2>> locked_, shaped_;
};

/// x_L = centre + amplitude sin(omega t + phase) per axis, x_E constant [m, rad/s, rad].
std::shared_ptr<GraspCurveReference> sinusoidGraspReference(const Vec2& locked_centre,
                                                            const Vec2& locked_amplitude,
                                                            const Vec2& omega, const Vec2& phase,
                                                            const Vec2& shaped);

/// The chapter-7 protocol as printed (eqs. 6-64, 6-65).
std::shared_ptr<GraspCurveReference> thesisGraspReference();

}  // namespace softgrip
