// GripperRig: the simulated two-finger gripper of thesis chapter 7 (docs/virtual_rig.md,
// "Two-finger gripper"): two single-finger virtual rigs (each its own true finger, valves,
// sensors, noise seed, camera and external force profile in its base frame) and the object
// they hold, all in the gripper frame (model/gripper_frame.hpp: y down, finger 1 = index 0
// at +x, mirrored).
//
// One sample period is substeps() sub-steps of h; in each
//   1. both fingers take their sub-step (VirtualRigT::subStep) with the object frozen, the
//      contact force as an extra tip force field at every ROS2 stage and its stiffness
//      k_n n n^T + k_t (I - n n^T) and damping in the W matrix;
//   2. the object takes its step with the tips frozen where the fingers left them
//      (velocity Verlet, GraspedObject), then its friction anchors slide;
// then both rigs end the period (clock, sensors, cameras). A staggered (semi-implicit)
// coupling: its error against the same scheme at 1/16 of the step is measured and documented.
// advance() does not allocate.
#pragma once

#include <array>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/model/gripper_frame.hpp"
#include "softgrip/plant/grasped_object.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip {

/// Longest automatic sub-step [s] with the object: 0.25 ms. On a grasp run the fingers are
/// 8.4e-4 rad and the object 33 um off the same scheme at 1/16 of the step; at the single
/// finger's 0.5 ms (kRos2MaxStepContact) they are 2.7e-3 rad and 0.11 mm off, above the
/// flex noise (docs/virtual_rig.md; the fingertip contact is 10x stiffer than the obstacle).
constexpr double kGripperMaxStep = 2.5e-4;

struct GripperRigConfig {
  /// Finger 1 (index 0, at +x) and finger 2; their sample rates must be equal, and their
  /// substeps too when given (0 = automatic: steps of at most kGripperMaxStep with the object,
  /// shorter if the object's own step needs it; without the object each rig's own rule).
  std::array<VirtualRigConfig, 2> finger;
  GripperFrame frame;
  bool object_enabled = true;  ///< false: two fingers and no object
  GraspedObjectConfig object;
  FingertipContactConfig contact;
  SupportConfig support;  ///< a support under the object at its start (off by default)
  /// @throw InvalidRigConfig naming the key ("object.mass", "finger2.sample_rate").
  void validate() const;
};

class GripperRig {
 public:
  /// @throw InvalidRigConfig naming the key of a bad config value.
  GripperRig(const FingerModelT<2>& finger1, const FingerModelT<2>& finger2, const GripperRigConfig& cfg);
  GripperRig(const GripperRig&) = delete;  // the contact fields point back at this rig
  GripperRig& operator=(const GripperRig&) = delete;

  /// Both fingers at rest at q0 = (finger 1 seg 1, seg 2, finger 2 seg 1, seg 2) [rad],
  /// chambers vented; the object (if enabled) at rest centred between the tips and turned to
  /// the line between them, or at `pose` (x, y [m], angle [rad], gripper frame).
  void reset(const Vec<4>& q0);
  void reset(const Vec<4>& q0, const Vec3& pose);
  /// The same with the chambers at p0 [bar] and the valves holding it (a grasp already made).
  void reset(const Vec<4>& q0, const Vec3& pose, const Vec<4>& p0);
  /// Valve commands (finger 1 seg 1, seg 2, finger 2 seg 1, seg 2) [bar].
  void setCommand(const Vec<4>& p);
  /// One sample period.
  void advance();

  /// Stacked q, p of both fingers; tips[0], tips[1] = finger 1's, finger 2's camera sample in the
  /// gripper frame (invalid when that camera is off).
  const MeasurementT<4>& measurement() const { return meas_; }
  /// Angles and pressures; the tip only when both cameras are on.
  unsigned provides() const;

  // --- truth, for analysis ----------------------------------------------------------------
  double time() const { return rigs_[0].time(); }
  Vec<4> q() const { return stack(rigs_[0].q(), rigs_[1].q()); }
  Vec<4> dq() const { return stack(rigs_[0].dq(), rigs_[1].dq()); }
  Vec<4> chamberPressure() const { return stack(rigs_[0].chamberPressure(), rigs_[1].chamberPressure()); }
  Vec<4> command() const { return stack(rigs_[0].command(), rigs_[1].command()); }
  /// True tip of finger i (0 or 1) [m], gripper frame, with base and junction deflection.
  Vec2 tip(int finger) const;
  /// Both tips (x1, y1, x2, y2) [m] and the external forces on them [N], gripper frame.
  Vec<4> tip() const { return stack(tip(0), tip(1)); }
  Vec<4> tipForce() const {
    return stack(GripperFrame::vectorToGripper(0, rigs_[0].tipForce()), GripperFrame::vectorToGripper(1, rigs_[1].tipForce()));
  }
  /// Object pose (x, y [m], angle [rad]) and velocity; zero when the object is disabled.
  Vec3 objectPose() const { return cfg_.object_enabled ? object_.pose() : Vec3::Zero(); }
  Vec3 objectVelocity() const { return cfg_.object_enabled ? object_.velocity() : Vec3::Zero(); }
  /// Finger i's contact with the object (point and normal in the gripper frame).
  ContactState contact(int finger) const;
  bool dropped() const { return cfg_.object_enabled && object_.dropped(); }
  /// Take the object's support away or put it back (GraspedObject::setSupport; no effect
  /// without an enabled support). A runner does it when the controller says the grasp is
  /// loaded or placed, as the arm carrying a hand lifts it off a table and sets it down.
  /// A scheduled support (SupportConfig::scheduled) follows its schedule in advance() instead.
  void setSupport(bool present) {
    if (cfg_.object_enabled) object_.setSupport(present);
  }
  bool supportPresent() const { return cfg_.object_enabled && object_.supportPresent(); }
  double dropTime() const { return cfg_.object_enabled ? object_.dropTime() : -1.0; }
  const GraspedObject& object() const { return object_; }
  const VirtualRigT<2>& finger(int i) const { return rigs_[check(i)]; }
  const GripperRigConfig& config() const { return cfg_; }
  int substeps() const { return rigs_[0].substeps(); }

 private:
  /// The object's contact force on finger i's tip, in that finger's base frame.
  class ContactField : public TipForceField {
   public:
    ContactField(const GripperRig& g, int i) : g_(g), i_(i) {}
    Vec2 force(const Vec2& w, const Vec2& v) const override;
    void jacobians(const Vec2& w, Mat2& stiffness, Mat2& damping) const override;

   private:
    const GripperRig& g_;
    int i_;
  };
  static int check(int i);
  static Vec<4> stack(const Vec<2>& a, const Vec<2>& b);
  static GripperRigConfig withSubsteps(const FingerModelT<2>& f1, const FingerModelT<2>& f2, GripperRigConfig c);
  void handTipsToObject();
  void updateMeasurement();

  GripperRigConfig cfg_;
  std::array<VirtualRigT<2>, 2> rigs_;
  GraspedObject object_;
  std::array<ContactField, 2> fields_;
  MeasurementT<4> meas_;
};

/// The gripper's settings (core/settings.hpp): finger1/finger2 are the virtual rig's table,
/// base_separation the frame's, object and contact the grasped object's.
inline const settings::Table<GripperRigConfig>& gripperRigSettings() {
  using C = GripperRigConfig;
  using namespace settings;
  static const Table<C> t{
      nested("finger1", &C::finger, 0, virtualRigSettings(),
             "finger 1's virtual rig settings (the table above; sample rates must match, substeps too if given)",
             {false, false, /*documented_elsewhere=*/true}),
      nested("finger2", &C::finger, 1, virtualRigSettings(), "finger 2's, the same keys", {false, false, true}),
      inlined(&C::frame, gripperFrameSettings()),
      flag("object_enabled", &C::object_enabled, "false: two fingers, no object"),
      nested("object", &C::object, graspedObjectSettings(), "the held object"),
      nested("contact", &C::contact, fingertipContactSettings(), "the fingertip-object contact (both tips alike)"),
      nested("support", &C::support, supportSettings(), "a support the object rests on until the grasp is loaded"),
  };
  return t;
}

}  // namespace softgrip
