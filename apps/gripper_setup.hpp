// What softgrip-virtual-rig --gripper (and softgrip-rig --gripper) build from a RigConfig's
// [gripper] section (docs/rig.md, "The gripper"): the GripperRig (two virtual fingers and the
// held object) behind the emulated board, started from a grasp already made.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>

#include "params_file.hpp"
#include "rig_config.hpp"
#include "softgrip/control/controller.hpp"
#include "softgrip/control/grasp_reference.hpp"
#include "softgrip/io/board_emulator.hpp"
#include "softgrip/plant/gripper_rig.hpp"

namespace softgrip::apps {

/// The gripper controller `name` (gripper.controller or --controller: "shaped-locked") on
/// finger 1's model (`finger1`: --params, else the thesis finger x controller.estimate_scale)
/// and finger 2's (gripper.finger2_params, the same default), in the frame of
/// gripper.base_separation_mm, p_max the smallest segment p_max_bar, knowing the slope limit.
/// @throw ConfigError.
std::unique_ptr<GripperControllerT> makeGripperController(const RigConfig& c, const std::string& name,
                                                          const IdentifiedParams* finger1 = nullptr);
/// The gripper reference named by gripper.reference / --reference: "thesis-7" or
/// "sine:CX,CY,AX,AY,OMEGA,EX,EY" (m, rad/s). @throw ConfigError.
std::shared_ptr<GraspReferenceGenerator> makeGraspReference(const std::string& spec);

/// The virtual gripper: both fingers as [virtual_rig] says (finger 2 with the next noise
/// seed, so the fingers' noise is independent, and its own segments' p_max), the frame of
/// gripper.base_separation_mm, the thesis object when gripper.object is true.
GripperRigConfig gripperRigConfig(const RigConfig& c);

/// A grasp already made (the C++ twin of softgrip.gripper.grasp_start): each finger settled
/// alone for `settle_s` at chamber pressures p [bar] (segment 1, 2) against a fixed wall
/// where the object's side face will be (the rig's contact stiffness and damping); without
/// `against_faces`, settled in free air (the fingers open around an object on its support).
/// Returns the four angles q0; rig.reset(q0, pose, p0) then starts with the fingers in their
/// contact equilibrium and only the object's weight not yet carried.
Vec<4> graspStartAngles(const GripperRigConfig& g, const Vec2& p, double settle_s = 3.0, bool against_faces = true);

/// Where the virtual gripper starts, the same for softgrip-virtual-rig --gripper and the
/// offline twin: without the object at rest at virtual_rig.q0_rad and gripper.q0_finger2_rad,
/// vented; with it, both fingers at gripper.start_pressure_bar, the valves holding them, either
/// holding the object (the grasp made) or, with [gripper.support], open around it on its
/// support. @throw ConfigError when the open fingers' tips would stand inside the object.
struct GripperStart {
  Vec<4> q0 = Vec<4>::Zero();
  Vec<4> p0 = Vec<4>::Zero();
  bool pressurised = false;  ///< the chambers start at p0 (else vented)
  double gap = 0.0;          ///< [m] open start: each tip's clearance from its face (else 0)
};
GripperStart gripperStart(const RigConfig& c, const GripperRigConfig& g);

/// Adapts GripperRig (plant layer) to the board emulator: four segments, finger 1 on the
/// config's segments 1-2, finger 2 on 3-4, started at gripperStart().
class GripperRigPlant : public io::BoardPlant {
 public:
  explicit GripperRigPlant(const RigConfig& c) : GripperRigPlant(c, gripperRigConfig(c)) {}
  /// With the gripper's settings given (e.g. gripperRigConfig(c) with the cameras on).
  GripperRigPlant(const RigConfig& c, const GripperRigConfig& g);
  int segments() const override { return 4; }
  void setCommand(const double p_cmd[2]) override { rig_.setCommand(Vec<4>(p_cmd[0], p_cmd[1], p_cmd[2], p_cmd[3])); }
  void advance(double) override {
    rig_.advance();
    if (on_advance_) on_advance_(rig_);
  }
  /// Called after every plant sample (the tip senders hook the cameras' frames here).
  void onAdvance(std::function<void(const GripperRig&)> f) { on_advance_ = std::move(f); }
  void read(double q[2], double p[2]) const override;
  void vent() override { rig_.setCommand(Vec<4>::Zero()); }
  /// One line "gripper_final object_enabled=0|1 object_x_m=.. object_y_m=.. object_angle_rad=..
  /// dropped=0|1 drop_time_s=.. p_chamber_bar=a,b,c,d object_speed_m_s=.. support_present=0|1
  /// support_force_N=.. start_gap_m=.. start_x_m=.. start_y_m=.." (what the end-to-end test
  /// reads; start_*: the object's centre at the start).
  void report(std::FILE* out) const;
  GripperRig& rig() { return rig_; }

 private:
  GripperRig rig_;
  GripperStart start_;
  Vec3 start_pose_ = Vec3::Zero();
  std::function<void(const GripperRig&)> on_advance_;
};

}  // namespace softgrip::apps
