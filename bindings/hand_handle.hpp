// The C++ object behind softgrip._core.HandRig: a hand rig of K fingers, fixed-size when every
// finger has two segments, dynamic otherwise. bind_control.cpp runs it in the closed loop.
#pragma once

#include "sized.hpp"
#include "softgrip/plant/hand_rig.hpp"

namespace softgrip::py_bind {

/// n: the stacked entries, fingers * segments.
struct HandRigHandle : Sized<HandRigT> {
  int fingers = 0, segments = 0;
};

}  // namespace softgrip::py_bind
