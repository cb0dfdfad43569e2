// The C++ object behind softgrip._core.ShapedLockedController, shared by the controller's own
// bindings and the grasp closed loop's (bind_grasp_loop.cpp).
#pragma once

#include <memory>

#include "softgrip/control/shaped_locked_controller.hpp"

namespace softgrip::py_bind {

struct GripperControllerHandle {
  std::unique_ptr<ShapedLockedController> c;
  const ShapedLockedController& get() const { return *c; }
};

}  // namespace softgrip::py_bind
