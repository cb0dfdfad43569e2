// A simulated run's record (control/run_record.hpp) as the dict softgrip.record.Record.from_run
// reads: the layout, the columns with their units, the T x C table, and the run's outcome.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "softgrip/control/run_record.hpp"

namespace softgrip::py_bind {

inline pybind11::dict recordDict(RunRecord&& r, const std::string& controller) {
  namespace py = pybind11;
  py::dict d;
  d["fingers"] = r.layout.fingers;
  d["segments"] = r.layout.segments;
  d["space"] = std::string(record::spaceKey(r.layout.space));
  std::vector<std::string> groups, names, units;
  for (const auto& [bit, name] : record::kGroupNames)
    if (r.layout.groups & bit) groups.push_back(name);
  for (const record::Column& c : r.columns) names.push_back(c.name), units.push_back(c.unit);
  d["groups"] = groups;
  d["signals"] = r.layout.signals;
  d["columns"] = names;
  d["units"] = units;
  d["data"] = std::move(r.data);
  d["controller"] = controller;
  d["outcome"] = py::dict();
  return d;
}

}  // namespace softgrip::py_bind
