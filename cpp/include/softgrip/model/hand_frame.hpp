// Where the fingers of a hand sit: K planar fingers, each placed in the hand frame by the pose
// of its base (docs/conventions.md, "The hand frame"). A finger's own base frame has x along its
// bending direction and y along the unbent finger; the hand frame sees it through
//   hand = base_i + R(angle_i) M_i local,   M_i = diag(-1, 1) when mirrored, else identity,
// so a mirrored finger bends towards -x of its rotated frame. The same map carries points
// (with base_i), and velocities, forces and Jacobian columns (without it).
//
// Fingers are stacked in depth: two fingers at the same place in the plane do not touch each
// other (a three-finger hand with two fingers opposing one is two planar fingers side by side
// in z). The thesis gripper is gripper(0.2): finger 1 at +x mirrored, finger 2 at -x.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/core/controller_types.hpp"

namespace softgrip {

// (kMaxFingers, the most fingers a hand has, is core's: core/controller_types.hpp.)

/// The pose of one finger's base in the hand frame.
struct FingerPlacement {
  Vec2 base = Vec2::Zero();  ///< [m]
  double angle = 0.0;        ///< [rad] of the finger's frame about the hand's z axis
  bool mirrored = false;     ///< true: the finger bends towards the frame's -x
};

class HandFrame {
 public:
  /// @throw std::invalid_argument for no fingers, more than kMaxFingers, or a non-finite pose.
  explicit HandFrame(std::vector<FingerPlacement> fingers) : fingers_(std::move(fingers)) {
    if (fingers_.empty() || int(fingers_.size()) > kMaxFingers)
      throw std::invalid_argument("HandFrame: a hand has 1 to " + std::to_string(kMaxFingers) +
                                  " fingers, got " + std::to_string(fingers_.size()));
    for (std::size_t i = 0; i < fingers_.size(); ++i)
      if (!fingers_[i].base.allFinite() || !std::isfinite(fingers_[i].angle))
        throw std::invalid_argument("HandFrame: finger " + std::to_string(i + 1) + ": base and angle must be finite");
  }

  /// One finger whose base frame is the hand frame.
  static HandFrame single() { return HandFrame({FingerPlacement{}}); }
  /// The thesis's two-finger gripper: bases `separation` [m] apart on x, origin midway,
  /// finger 1 at +x bending towards -x (mirrored), finger 2 at -x bending towards +x.
  static HandFrame gripper(double separation) {
    return opposed(1, 1, separation);
  }
  /// `first` fingers at +separation/2 bending towards -x and `second` at -separation/2
  /// bending towards +x, each side's fingers stacked in depth (finger order: the +x side first).
  static HandFrame opposed(int first, int second, double separation) {
    if (!(std::isfinite(separation) && separation > 0.0))
      throw std::invalid_argument("HandFrame: separation must be finite and > 0 [m]");
    std::vector<FingerPlacement> f;
    for (int i = 0; i < first; ++i) f.push_back({Vec2(0.5 * separation, 0.0), 0.0, true});
    for (int i = 0; i < second; ++i) f.push_back({Vec2(-0.5 * separation, 0.0), 0.0, false});
    return HandFrame(std::move(f));
  }

  int fingers() const { return int(fingers_.size()); }
  const FingerPlacement& placement(int i) const { return fingers_.at(std::size_t(i)); }

  /// A direction (velocity, force) of finger i's base frame in the hand frame, and back.
  Vec2 vectorToHand(int i, const Vec2& v) const { return rotation(i) * v; }
  Vec2 vectorToFinger(int i, const Vec2& v) const { return rotation(i).transpose() * v; }
  /// A point of finger i's base frame in the hand frame, and back [m].
  Vec2 pointToHand(int i, const Vec2& p) const { return placement(i).base + vectorToHand(i, p); }
  Vec2 pointToFinger(int i, const Vec2& w) const { return vectorToFinger(i, w - placement(i).base); }
  /// R(angle_i) M_i: finger i's base-frame axes in the hand frame (orthonormal).
  Mat2 rotation(int i) const {
    const FingerPlacement& f = placement(i);
    const double c = std::cos(f.angle), s = std::sin(f.angle), m = f.mirrored ? -1.0 : 1.0;
    Mat2 r;
    r << m * c, -s, m * s, c;
    return r;
  }

 private:
  std::vector<FingerPlacement> fingers_;
};

}  // namespace softgrip
