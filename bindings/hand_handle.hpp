// The C++ object behind softgrip._core.HandRig: a hand rig of K fingers, fixed-size when every
// finger has two segments, dynamic otherwise. bind_control.cpp runs it in the closed loop.
#pragma once

#include <memory>

#include "softgrip/plant/hand_rig.hpp"

namespace softgrip::py_bind {

struct HandRigHandle {
  std::unique_ptr<HandRigT<2>> rig2;
  std::unique_ptr<HandRigT<Dynamic>> rigN;
  int fingers = 0, segments = 0;
  int n() const { return fingers * segments; }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) { return rig2 ? fn(*rig2) : fn(*rigN); }
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const { return rig2 ? fn(*rig2) : fn(*rigN); }
};

}  // namespace softgrip::py_bind
