// The gripper frame of a two-finger gripper (chapter 7; docs/conventions.md): origin midway
// between the finger bases, the bases base_separation apart on the x axis, y pointing down
// along the unbent fingers. Finger 1 (index 0 here) sits at x = +base_separation/2 and bends
// towards -x: it is the mirror image of finger 2 (index 1, at -base_separation/2, bending
// towards +x). A finger's own base frame has x along its bending direction, so
//   world = base_i + mirror_i * local,  mirror_0 = diag(-1, 1), mirror_1 = identity.
// The mirror is its own inverse and its own transpose; it maps points, velocities and forces
// alike (and turns a Jacobian J_local into mirror_i * J_local).
#pragma once

#include "softgrip/core/settings.hpp"
#include "softgrip/core/types.hpp"

namespace softgrip {

struct GripperFrame {
  double base_separation = 0.2;  ///< distance between the finger bases [m] (the thesis: 200 mm)

  /// Base of finger i (0 or 1) in the gripper frame [m].
  Vec2 base(int i) const { return Vec2(i == 0 ? 0.5 * base_separation : -0.5 * base_separation, 0.0); }
  /// x-sign of finger i's bending direction in the gripper frame (-1 for finger 1, +1 for finger 2).
  static double mirrorSign(int i) { return i == 0 ? -1.0 : 1.0; }
  /// A direction (velocity, force) of finger i's base frame in the gripper frame, and back.
  static Vec2 vectorToGripper(int i, const Vec2& v) { return Vec2(mirrorSign(i) * v.x(), v.y()); }
  static Vec2 vectorToFinger(int i, const Vec2& v) { return vectorToGripper(i, v); }
  /// A point of finger i's base frame in the gripper frame, and back [m].
  Vec2 pointToGripper(int i, const Vec2& p) const { return base(i) + vectorToGripper(i, p); }
  Vec2 pointToFinger(int i, const Vec2& w) const { return vectorToFinger(i, w - base(i)); }
};

/// The frame's settings (core/settings.hpp): the gripper's table lists them as its own keys.
inline const settings::Table<GripperFrame>& gripperFrameSettings() {
  using namespace settings;
  static const Table<GripperFrame> t{
      number("base_separation", &GripperFrame::base_separation, "m", positive(), "distance between the finger bases (thesis chapter 7)"),
  };
  return t;
}

}  // namespace softgrip
