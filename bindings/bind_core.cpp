// softgrip._core: the facts of the core layer that Python needs too, from their one C++
// definition (core/lowpass.hpp, core/record_schema.hpp).
#include <pybind11/stl.h>

#include "registry.hpp"
#include "softgrip/core/lowpass.hpp"
#include "softgrip/core/record_schema.hpp"

namespace softgrip::py_bind {
namespace {

namespace py = pybind11;

record::Space spaceArg(const std::string& s) {
  for (record::Space sp : {record::Space::None, record::Space::Joint, record::Space::Tip, record::Space::Gripper})
    if (s == record::spaceKey(sp)) return sp;
  throw py::value_error("record space '" + s + "': expected none, joint, tip or gripper");
}

unsigned groupsArg(const std::vector<std::string>& names) {
  unsigned g = 0;
  for (const std::string& n : names) {
    bool known = false;
    for (const auto& [bit, name] : record::kGroupNames)
      if (n == name) g |= bit, known = true;
    if (!known) throw py::value_error("record group '" + n + "' is not one of the schema's");
  }
  return g;
}

void bindRecord(py::module_& m) {
  m.attr("RECORD_SCHEMA_VERSION") = record::kSchemaVersion;
  m.attr("RECORD_MAX_SEGMENTS") = record::kMaxSegments;
  std::vector<std::string> groups;
  for (const auto& [bit, name] : record::kGroupNames) groups.push_back(name);
  m.attr("RECORD_GROUPS") = groups;
  m.def("record_columns",
        [](int fingers, int segments, const std::string& space, const std::vector<std::string>& groups,
           const std::vector<std::string>& signals) {
          std::vector<std::pair<std::string, std::string>> out;
          try {
            for (const record::Column& c : record::columns({fingers, segments, spaceArg(space), groupsArg(groups), signals}))
              out.emplace_back(c.name, c.unit);
          } catch (const std::invalid_argument& e) {
            throw py::value_error(e.what());
          }
          return out;
        },
        py::arg("fingers"), py::arg("segments"), py::arg("space"), py::arg("groups") = std::vector<std::string>{},
        py::arg("signals") = std::vector<std::string>{},
        "The record's columns [(name, unit)] for K fingers of n segments, a reference space (none, joint, tip, "
        "gripper), optional groups (RECORD_GROUPS) and controller signal names (core/record_schema.hpp).");
  m.def("record_segment_column", &record::segmentColumn, py::arg("base"), py::arg("fingers"), py::arg("finger"),
        py::arg("segment"), "Column of a per-segment quantity (1-based finger and segment).");
  m.def("record_finger_column", &record::fingerColumn, py::arg("base"), py::arg("fingers"), py::arg("finger"),
        "Column of a per-finger quantity (1-based finger).");
}

void bindCore(py::module_& m) {
  m.def("lowpass_coefficient", &lowPassCoefficient, py::arg("cutoff_hz"), py::arg("dt"),
        "Coefficient a of the flex sensor's first-order low-pass y_k = y_{k-1} + a (x_k - y_{k-1}), "
        "exact for a held input: a = 1 - exp(-2 pi cutoff_hz dt); 1 (no filter) for cutoff_hz 0.");
  bindRecord(m);
}

const RegisterBinder reg(-10, &bindCore);

}  // namespace
}  // namespace softgrip::py_bind
