#include <algorithm>

#include "registry.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "softgrip C++ core: PCC model, plant, controllers, rig IO";
  auto& list = softgrip::py_bind::binders();
  std::stable_sort(list.begin(), list.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& entry : list) entry.second(m);
}
