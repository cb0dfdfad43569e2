// The VirtualRig config dict <-> VirtualRigConfig (defined in bind_plant.cpp), for bindings
// that configure virtual rigs inside something larger (the gripper's finger1/finger2).
#pragma once

#include <pybind11/pybind11.h>

#include "softgrip/plant/virtual_rig_config.hpp"

namespace softgrip::py_bind {

namespace py = pybind11;

/// A VirtualRig config dict (or None: the defaults) -> a validated config. Unknown keys raise
/// KeyError, bad values ValueError, both naming the key; `seed` (if not None) overrides.
VirtualRigConfig parseRigConfig(py::object cfg, py::object seed);
/// The config as the same dict.
py::dict rigConfigDict(const VirtualRigConfig& c);

}  // namespace softgrip::py_bind
