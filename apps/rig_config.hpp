// The rig's TOML configuration (docs/conventions.md section 5; every key is listed in docs/rig.md).
// Loading is strict: a wrong type, a value out of range, a missing required key or an
// unknown key is refused with "file:line:col: key: what is wrong".
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "config_error.hpp"
#include "softgrip/control/controller_settings.hpp"
#include "softgrip/plant/grasped_object.hpp"
#include "softgrip/plant/virtual_rig_config.hpp"
#include "softgrip/io/board_emulator.hpp"
#include "softgrip/rt/rig_loop.hpp"

namespace softgrip::apps {

struct ReferenceConfig {
  std::string kind = "sine";  ///< "sine" | "hold"
  Vec2 offset = Vec2(0.8, 0.8), amplitude = Vec2(0.4, 0.4), omega = Vec2(2.0, 2.0), phase = Vec2::Zero();
};

/// The fingertip's source and the Cartesian controllers' reference ([tip]; docs/rig.md).
struct TipConfig {
  std::string source = "none";          ///< "none" | "udp" (the tip stream of docs/protocol.md)
  std::string bind = "127.0.0.1:47000";  ///< where the rig receives the stream
  int finger = 0;                       ///< the finger id of the tips it follows
  /// Fingertip reference: "reachable" (5 mm circle around the tip at q = (0.9, 1.1) rad),
  /// "thesis-6" (chapter 6, as printed) or "ellipse:CX,CY,AX,AY,OMEGA" [m], [m], [rad/s].
  std::string reference = "reachable";
};

struct ControllerConfig {
  std::string name = "adaptive";  ///< "adaptive" | "pid" | "constant" | "cartesian-adaptive" | "cartesian-fl"
  /// [controller.adaptive]: the preset (control/adaptive_gain_presets.hpp: "normalised" |
  /// "thesis") and the table's keys, applied over the preset's gains when the controller is
  /// built (the normalised preset needs the finger's model; the keys were checked at load).
  std::string adaptive_preset = "normalised";
  std::function<void(AdaptiveSlidingGains&)> adaptive_keys = [](AdaptiveSlidingGains&) {};
  /// [controller.pid] and [controller.constant] over their structs' defaults.
  PidGains pid;
  ConstantPressureGains constant;
  double estimate_scale = 1.0;  ///< controller's model = scale * thesis parameters (mass, K, D)
  /// [controller.cartesian_adaptive] and [controller.cartesian_fl]: the fingertip controllers'
  /// gains (the control layer's defaults when absent); p_max and the slope limit come from the rig.
  CartesianAdaptiveGains cartesian_adaptive;
  CartesianFlGains cartesian_fl;
  /// Where cartesian_adaptive's observer compliance came from: "" (the default 0), "keys"
  /// (compliance_rad_per_N_m) or the `softgrip identify-compliance` JSON it was read from.
  std::string compliance_source;
};

/// [virtual_rig]: the plant's settings (every key of plant/virtual_rig_config.hpp's table but
/// sample_rate and p_max, which come from [loop] and the segments) and the app's own two.
struct VirtualRigSection {
  VirtualRigConfig plant;
  double command_timeout_s = 0.05;  ///< the emulated board's own command watchdog
  Vec2 q0 = Vec2::Zero();
  /// The plant's finger (one-finger runs): a `softgrip identify --out` parameter file, its path
  /// resolved against the rig file's folder; empty: the thesis finger.
  std::string finger;
};

/// The two-finger gripper ([gripper]; softgrip-rig --gripper, softgrip-virtual-rig --gripper):
/// finger 1 is the [[segment]] finger, finger 2's two segments are [[gripper.segment]] (they
/// fill loop.segment[2..3]). docs/rig.md, "The gripper".
struct GripperConfig {
  bool present = false;              ///< the file has a [gripper] table
  double base_separation = 0.2;      ///< distance between the finger bases [m]
  std::string controller = "shaped-locked";
  /// Gripper reference of --reference config: "thesis-7" (x_E = (20, 0) mm, x_L = (10 + 10 sin 3t,
  /// 81 - 17 sin 3t) mm) or "sine:CX,CY,AX,AY,OMEGA,EX,EY" (x_L = C + A sin(OMEGA t), x_E = E; m, rad/s).
  std::string reference = "thesis-7";
  /// Finger 2's model for the controller: a parameter file as --params (""; the thesis finger
  /// x controller.estimate_scale, as finger 1 without --params).
  std::string finger2_params;
  bool object = true;                ///< virtual rig only: the held object between the tips
  Vec2 q0_finger2 = Vec2::Zero();    ///< virtual rig only, without the object: finger 2's initial angles [rad]
  /// Virtual rig only, with the object: it starts held, both fingers at these chamber
  /// pressures (segment 1, 2) [bar] in their contact equilibrium (apps/gripper_setup.hpp).
  Vec2 start_pressure = Vec2(1.0, 1.5);
  /// Virtual rig only: [gripper.support], the support the object rests on (plant/grasped_object.hpp).
  /// Enabled, the grasp is not made: the fingers start open at start_pressure_bar around the
  /// object on it, and it goes and comes back on its schedule (remove_at, return_at).
  SupportConfig support;
  /// [gripper.shaped_locked]: the preset ("default": ShapedLockedGains(), "thesis": Tables
  /// 6.1, 6.2) with the keys given there over it; p_max and the slope limit come from the rig.
  std::string preset = "default";
  ShapedLockedGains gains;
};

/// A hand of K fingers of two segments ([hand]; softgrip-rig --hand, softgrip-virtual-rig
/// --hand): finger 1 is the [[segment]] finger, fingers 2..K's segments are [[hand.segment]]
/// (2 (K - 1) tables, finger-major; they fill loop.segment[2 .. 2K - 1]). Every finger runs
/// its own `controller` (a bending-angle controller of makeController) on finger 1's model or
/// its own ([[hand.finger]], K - 1 tables), and follows the config's [reference], or fingers
/// 2..K their own [[hand.reference]] (K - 1 tables with [reference]'s keys). docs/rig.md, "A
/// hand of K fingers".
/// One of fingers 2..K's [[hand.finger]] tables: its own models, each path resolved against
/// the rig file's folder; empty: finger 1's.
struct HandFingerConfig {
  std::string params;  ///< the controller's model: a parameter file as --params
  std::string plant;   ///< virtual rig only: the plant's finger, as virtual_rig.finger
  /// Virtual rig only: [hand.finger.virtual_rig]'s keys over [virtual_rig]'s (with the seed
  /// + i of finger i + 1): this finger's sensors and valves.
  VirtualRigConfig virtual_rig;
};

struct HandConfig {
  bool present = false;  ///< the file has a [hand] table
  int fingers = 3;
  std::string controller = "pid";
  std::vector<ReferenceConfig> references;  ///< fingers 2..K's own; empty: [reference] for all
  std::vector<HandFingerConfig> finger;     ///< fingers 2..K's own models; empty: finger 1's for all
};

struct RigConfig {
  std::string source;  ///< the file it came from
  std::string transport = "serial";  ///< "serial" | "can"
  std::string device = "/dev/ttyACM0";
  int baud = 1000000;
  std::string can_interface = "can0";
  std::string realtime = "try";
  int priority = 80, cpu = -1;
  rt::RigLoopConfig loop;
  ControllerConfig controller;
  ReferenceConfig reference;
  std::string log_path;
  VirtualRigSection virtual_rig;
  TipConfig tip;
  GripperConfig gripper;
  HandConfig hand;
};

/// @throw ConfigError naming the file, line, column and key.
RigConfig loadRigConfig(const std::string& path);

/// Parses a --reference argument: "config", "hold", "free" (0.8 + 0.4 sin 2t), "constrained"
/// (0.7 + 0.3 sin 2t), "pid" (0.8 + 0.4 sin(3t), seg. 2 phase 1.57) or
/// "sine:OFFSET,AMPLITUDE,OMEGA[,PHASE2]". @throw ConfigError.
void applyReferenceArg(const std::string& arg, ReferenceConfig& ref);

/// True for the fingertip (task-space) controllers' names.
bool isTipController(const std::string& name);

}  // namespace softgrip::apps
