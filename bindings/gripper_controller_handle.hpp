// The C++ object behind _core.ShapedLockedController, in a header so that other bindings (a
// gripper closed loop) can take the Python object and run its GripperControllerT.
#pragma once

#include <memory>

#include "softgrip/control/shaped_locked_controller.hpp"

namespace softgrip::py_bind {

struct GripperControllerHandle {
  std::unique_ptr<ShapedLockedController> c;
  const ShapedLockedController& get() const { return *c; }
  /// The controller as the gripper loop runs it.
  GripperControllerT& controller() { return *c; }
};

}  // namespace softgrip::py_bind
