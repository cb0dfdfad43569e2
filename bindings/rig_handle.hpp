// The C++ object behind Python's softgrip.VirtualRig (defined in bind_plant.cpp): the rig of
// a FingerHandle, fixed-size for n = 2. In a header so that other layers' bindings (the
// closed-loop simulator, bind_control.cpp) can accept a VirtualRig argument.
#pragma once

#include "convert.hpp"
#include "finger_handle.hpp"
#include "sized.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::py_bind {

struct RigHandle : Sized<VirtualRigT> {
  RigHandle(const FingerHandle& f, const VirtualRigConfig& c) {
    try {
      build(f.isTwo(), f.n(), [&](auto N) { return std::make_unique<VirtualRigT<N>>(f.at<N>(), c); });
    } catch (const InvalidRigConfig& e) {
      throw py::value_error(e.what());
    }
  }
};

}  // namespace softgrip::py_bind
