// The first-order low-pass of the flex sensor chain, discretised exactly for a zero-order-hold
// input: y_k = y_{k-1} + a (x_k - y_{k-1}), a = 1 - exp(-2 pi f_c dt). One definition for the
// rig's digital filter (rt/lowpass_filter.hpp), the virtual rig's flex filter sections and
// the Python sensor chain (softgrip.sensor, through _core.lowpass_coefficient).
#pragma once

#include <cmath>

namespace softgrip {

/// a = 1 - exp(-2 pi cutoff_hz dt), as -expm1 so that it keeps full precision when
/// cutoff_hz dt << 1. cutoff_hz = 0 means no filter: a = 1 (y_k = x_k).
inline double lowPassCoefficient(double cutoff_hz, double dt) {
  return cutoff_hz > 0.0 ? -std::expm1(-2.0 * M_PI * cutoff_hz * dt) : 1.0;
}

/// One step of the filter: y moves by a (x - y) towards x.
inline double lowPassStep(double y, double x, double a) { return y + a * (x - y); }

}  // namespace softgrip
