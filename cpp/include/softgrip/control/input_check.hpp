// The input checks every controller makes before touching its state: a non-finite sample
// (a broken flex sensor wire, a NaN from a calibration) must become zero pressure and a
// reported fault, never a NaN command.
#pragma once

#include <cmath>

#include "softgrip/control/controller.hpp"

namespace softgrip {

template <int N>
ControllerFault checkControllerInputs(double dt, const MeasurementT<N>& m,
                                      const ReferenceT<N>& r) {
  if (!std::isfinite(dt) || !(dt > 0.0)) return ControllerFault::InvalidTimeStep;
  if (!std::isfinite(m.t) || !m.q.allFinite() || !m.p.allFinite() ||
      (m.has_dq && !m.dq.allFinite()))
    return ControllerFault::NonFiniteMeasurement;
  if (!r.q.allFinite() || !r.dq.allFinite() || !r.ddq.allFinite())
    return ControllerFault::NonFiniteReference;
  return ControllerFault::Ok;
}

}  // namespace softgrip
