// Each bind_<layer>.cpp registers its binder here, so that adding a layer's bindings never
// touches module.cpp. Binders run in ascending `order` (model first: others use its types).
#pragma once

#include <pybind11/pybind11.h>

#include <utility>
#include <vector>

namespace softgrip::py_bind {

using Binder = void (*)(pybind11::module_&);

inline std::vector<std::pair<int, Binder>>& binders() {
  static std::vector<std::pair<int, Binder>> list;
  return list;
}

struct RegisterBinder {
  RegisterBinder(int order, Binder b) { binders().emplace_back(order, b); }
};

}  // namespace softgrip::py_bind
