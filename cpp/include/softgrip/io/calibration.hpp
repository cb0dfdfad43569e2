// Calibration of the board's raw channels (docs/conventions.md section 5, rig configuration):
//   flex:      q [rad]  = (counts - offset_counts) * rad_per_count
//   pressure:  p [bar]  = (counts - offset_counts) * bar_per_count
//   valve:     counts   = round(counts_at_zero + p_cmd [bar] * counts_per_bar), clamped to
//              [0, max_counts]
// Each reading also has a plausible range [min, max]; a reading outside it (a broken wire
// reads 0 or full scale) is a SensorFault.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "softgrip/io/messages.hpp"

namespace softgrip::io {

struct SensorChannel {
  int channel = 0;             ///< index into the sensor frame's counts, 0..3
  double offset_counts = 0.0;  ///< counts at zero angle / zero gauge pressure
  double per_count = 1.0;      ///< rad or bar per count (non-zero; negative = inverted)
  double min = -INFINITY;      ///< plausible range of the calibrated value
  double max = INFINITY;
  double toUnits(std::uint16_t counts) const { return (counts - offset_counts) * per_count; }
  /// Inverse map (used by the virtual rig to produce counts), rounded, clamped to 16 bit.
  std::uint16_t toCounts(double value, std::uint16_t max_counts = 65535) const;
};

struct ValveChannel {
  int channel = 0;
  double counts_at_zero = 0.0;  ///< command counts for 0 bar
  double counts_per_bar = 1.0;  ///< > 0
  std::uint16_t max_counts = 4095;
  std::uint16_t toCounts(double bar) const;
  double toBar(std::uint16_t counts) const { return (counts - counts_at_zero) / counts_per_bar; }
};

/// One finger segment: its flex sensor, its chamber's pressure sensor and valve, its limit.
struct SegmentCalibration {
  SensorChannel flex, pressure;
  ValveChannel valve;
  double p_max_bar = 2.0;  ///< commands are clamped to [0, p_max_bar]
};

/// Checks one segment; throws std::invalid_argument naming the key, e.g.
/// "segment[2].flex.rad_per_count: must be finite and non-zero". `prefix` is "segment[i]".
void validate(const SegmentCalibration& s, const std::string& prefix);

}  // namespace softgrip::io
