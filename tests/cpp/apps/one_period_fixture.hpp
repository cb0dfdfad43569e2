// What the one-period tests share: the board's calibration of a segment, the stepped host
// clock's start, and the comparison of a rig record (as written) with a simulator's record.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "../rt/record_csv.hpp"
#include "softgrip/control/run_record.hpp"
#include "softgrip/io/calibration.hpp"

namespace softgrip::test {

inline constexpr std::int64_t kOnePeriodStart = 1'000'000'000, kOnePeriodNs = 1'000'000;

/// A segment on board channel `ch`: 12-bit flex and pressure readings, valve counts per bar.
inline io::SegmentCalibration segmentOnChannel(int ch) {
  io::SegmentCalibration s;
  s.flex = {ch, 2048, 0.001, -1.0, 3.0};
  s.pressure = {ch, 400, 0.001, -0.3, 3.5};
  s.valve = {ch, 0, 1365, 4095};
  s.p_max_bar = 2.0;
  return s;
}

/// Every column the two records both have (time aside: the rig's is host time since the loop
/// started, the simulator's the plant's) must agree bit for bit over `periods` rows; returns
/// how many columns were compared (-1 after the first difference, which it reports).
inline int compareCommonColumns(const RecordCsv& rig, const RunRecord& sim, int periods) {
  if (rig.rows.size() < static_cast<std::size_t>(periods)) {
    ADD_FAILURE() << "the rig record has " << rig.rows.size() << " rows, fewer than " << periods;
    return -1;
  }
  int common = 0;
  for (std::size_t c = 0; c < sim.columns.size(); ++c) {
    const std::string& name = sim.columns[c].name;
    if (name == "t" || rig.col(name) == rig.names.size()) continue;
    ++common;
    for (int k = 0; k < periods; ++k)
      if (rig.value(std::size_t(k), name) != sim.data(k, Eigen::Index(c))) {
        ADD_FAILURE() << name << " differs at period " << k << ": " << rig.value(std::size_t(k), name) << " vs "
                      << sim.data(k, Eigen::Index(c));
        return -1;
      }
  }
  return common;
}

}  // namespace softgrip::test
