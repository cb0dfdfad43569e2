// The C++ object behind Python's softgrip.VirtualRig (defined in bind_plant.cpp): the rig of
// a FingerHandle, fixed-size for n = 2. In a header so that other layers' bindings (the
// closed-loop simulator, bind_control.cpp) can accept a VirtualRig argument.
#pragma once

#include <memory>

#include "convert.hpp"
#include "finger_handle.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip::py_bind {

struct RigHandle {
  std::unique_ptr<VirtualRig2> rig2;
  std::unique_ptr<VirtualRig> rigN;
  int n = 0;

  RigHandle(const FingerHandle& f, const VirtualRigConfig& c) : n(f.n()) {
    try {
      if (f.model2) rig2 = std::make_unique<VirtualRig2>(*f.model2, c);
      else rigN = std::make_unique<VirtualRig>(f.model, c);
    } catch (const InvalidRigConfig& e) {
      throw py::value_error(e.what());
    }
  }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) { return rig2 ? fn(*rig2) : fn(*rigN); }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const { return rig2 ? fn(*rig2) : fn(*rigN); }
};

}  // namespace softgrip::py_bind
