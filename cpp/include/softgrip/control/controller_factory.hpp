// Controllers by name, for configuration files and the rig's command line. One table names
// every controller softgrip builds by name: its canonical name (what name() returns, what logs
// and Python show), the spelling softgrip-rig's command line has always accepted, and its
// reference space: bending angles, the fingertip, or the two-finger gripper (chapter 7); the
// finger counts K it drives; and the name of its gains table (control/controller_settings.hpp:
// the rig's [controller.<gains>] table, the sweep's and docs' controller keys).
// Construction allocates; step() does not.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/cartesian_adaptive_controller.hpp"
#include "softgrip/control/cartesian_fl_controller.hpp"
#include "softgrip/control/pid_controller.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"

namespace softgrip {

/// What a controller's reference is, and so which factory builds it.
enum class ReferenceSpace {
  Joint,      ///< JointReferenceT, one finger: makeController
  Fingertip,  ///< TipReference, one finger: makeTipController
  Gripper,    ///< GripperReference, two fingers: makeGripperController
};

inline const char* toString(ReferenceSpace s) {
  switch (s) {
    case ReferenceSpace::Joint: return "a bending-angle controller";
    case ReferenceSpace::Fingertip: return "a fingertip controller";
    case ReferenceSpace::Gripper: return "a two-finger gripper controller";
  }
  return "unknown";
}

/// Any number of fingers (a joint controller runs on each through FingerwiseController).
inline constexpr int kAnyFingers = 0;

struct ControllerName {
  const char* name;      ///< canonical: the controller's name()
  const char* alias;     ///< the command-line spelling (the same when there is none)
  ReferenceSpace space;  ///< the reference it follows
  int fingers;           ///< the one K it drives, or kAnyFingers
  const char* gains;     ///< its gains table (controller_settings.hpp; the rig's [controller.<gains>])
  bool fingertip() const { return space == ReferenceSpace::Fingertip; }
  bool drives(int k) const { return k >= 1 && (fingers == kAnyFingers || fingers == k); }
  /// "any number of fingers", "K = 1"
  std::string fingersText() const {
    return fingers == kAnyFingers ? std::string("any number of fingers") : "K = " + std::to_string(fingers);
  }
};

/// The one table of controller names (the constant-pressure controller is the rig's test
/// helper: softgrip-rig builds it from its config).
inline constexpr std::array<ControllerName, 6> kControllerNames{{
    {"pid", "pid", ReferenceSpace::Joint, kAnyFingers, "pid"},
    {"adaptive_sliding", "adaptive", ReferenceSpace::Joint, kAnyFingers, "adaptive"},
    {"constant", "constant", ReferenceSpace::Joint, kAnyFingers, "constant"},
    {"cartesian_adaptive", "cartesian-adaptive", ReferenceSpace::Fingertip, 1, "cartesian_adaptive"},
    {"cartesian_fl", "cartesian-fl", ReferenceSpace::Fingertip, 1, "cartesian_fl"},
    {"shaped-locked", "shaped-locked", ReferenceSpace::Gripper, 2, "shaped_locked"},
}};

/// The entry whose canonical name or alias is `name`, or null.
inline const ControllerName* findController(const std::string& name) {
  for (const ControllerName& c : kControllerNames)
    if (name == c.name || name == c.alias) return &c;
  return nullptr;
}

/// "pid, adaptive_sliding (or adaptive), constant, ..." for error messages.
inline std::string controllerNameList() {
  std::string out;
  for (const ControllerName& c : kControllerNames) {
    out += (out.empty() ? "" : ", ") + std::string(c.name);
    if (std::string(c.alias) != c.name) out += " (or " + std::string(c.alias) + ")";
  }
  return out;
}

/// The controllers that drive k fingers, as "pid, adaptive_sliding (or adaptive), ...".
inline std::string controllersFor(int k) {
  std::string out;
  for (const ControllerName& c : kControllerNames)
    if (c.drives(k)) out += (out.empty() ? "" : ", ") + std::string(c.name);
  return out;
}

/// Refuses a controller that does not drive k fingers, naming what it drives and which do.
/// @throw std::invalid_argument "controller 'x' drives K = 2, not K = 3; for K = 3: pid, ...".
inline void requireFingers(const ControllerName& c, int k) {
  if (c.drives(k)) return;
  throw std::invalid_argument("controller '" + std::string(c.name) + "' drives " + c.fingersText() + ", not K = " +
                              std::to_string(k) + "; for K = " + std::to_string(k) + ": " + controllersFor(k));
}

/// Names makeController accepts (kept for callers of the old list).
inline std::string controllerNames() { return controllerNameList(); }

/// A bending-angle controller by name or alias. model: the controller's model (PID uses only
/// its alpha; adaptive-sliding takes its masses, stiffness and damping as the initial
/// estimate). Gains of the other controllers are ignored.
/// @throw std::invalid_argument for an unknown name or a fingertip controller's (listing the
/// known ones) or bad gains.
template <int N>
std::unique_ptr<ControllerT<N>> makeController(const std::string& name, const FingerModelT<N>& model,
                                               const PidGains& pid = PidGains(),
                                               const AdaptiveSlidingGains& adaptive = AdaptiveSlidingGains()) {
  const ControllerName* c = findController(name);
  const std::string canonical = c ? c->name : "";
  if (canonical == "pid") return std::make_unique<PidControllerT<N>>(model.alpha, pid);
  if (canonical == "adaptive_sliding") return std::make_unique<AdaptiveSlidingControllerT<N>>(model, adaptive);
  throw std::invalid_argument("controller '" + name + "': " +
                              (c ? std::string(toString(c->space)) + ", not a bending-angle one"
                                 : std::string("unknown")) +
                              "; expected one of " + controllerNameList());
}

/// A fingertip controller by name or alias, from its model (lengths, dynamics, alpha are the
/// initial estimates of the adaptive one; FL's nominal model).
/// @throw std::invalid_argument for an unknown name or a bending-angle controller's, or bad gains.
template <int N>
std::unique_ptr<TipControllerT<N>> makeTipController(const std::string& name, const FingerModelT<N>& model,
                                                     const CartesianAdaptiveGains& adaptive = CartesianAdaptiveGains(),
                                                     const CartesianFlGains& fl = CartesianFlGains()) {
  const ControllerName* c = findController(name);
  const std::string canonical = c ? c->name : "";
  if (canonical == "cartesian_adaptive") return std::make_unique<CartesianAdaptiveControllerT<N>>(model, adaptive);
  if (canonical == "cartesian_fl") return std::make_unique<CartesianFlControllerT<N>>(model, fl);
  throw std::invalid_argument("controller '" + name + "': " +
                              (c ? std::string(toString(c->space)) + ", not a fingertip one"
                                 : std::string("unknown")) +
                              "; expected one of " + controllerNameList());
}

/// A two-finger gripper controller by name or alias: estimate1, estimate2 are the models of
/// finger 1 (at +x, mirrored) and finger 2 (initial estimates), frame the gripper's geometry.
/// @throw std::invalid_argument for an unknown name or another space's, or bad gains.
inline std::unique_ptr<GripperControllerT> makeGripperController(
    const std::string& name, const FingerModelT<2>& estimate1, const FingerModelT<2>& estimate2,
    const GripperFrame& frame, const ShapedLockedGains& gains = ShapedLockedGains()) {
  const ControllerName* c = findController(name);
  const std::string canonical = c ? c->name : "";
  if (canonical == "shaped-locked")
    return std::make_unique<ShapedLockedController>(estimate1, estimate2, frame, gains);
  throw std::invalid_argument("controller '" + name + "': " +
                              (c ? std::string(toString(c->space)) + ", not a gripper one"
                                 : std::string("unknown")) +
                              "; expected one of " + controllerNameList());
}

}  // namespace softgrip
