// The input checks every controller makes before touching its state: a non-finite sample
// (a broken flex sensor wire, a NaN from a calibration) must become zero pressure and a
// reported fault, never a NaN command.
#pragma once

#include <cmath>

#include "softgrip/control/controller.hpp"

namespace softgrip {

/// dt, the measurement (t, q, p, dq when present, the tip when valid) and the reference of
/// either space. A tip sample that is invalid is not checked: the controller does not use it.
template <int N, class Reference>
ControllerFault checkControllerInputs(double dt, const MeasurementT<N>& m, const Reference& r) {
  if (!std::isfinite(dt) || !(dt > 0.0)) return ControllerFault::InvalidTimeStep;
  if (!std::isfinite(m.t) || !m.q.allFinite() || !m.p.allFinite() ||
      (m.has_dq && !m.dq.allFinite()) ||
      (m.tip.valid && !(std::isfinite(m.tip.t) && m.tip.x.allFinite())))
    return ControllerFault::NonFiniteMeasurement;
  if (!ReferenceTraits<Reference>::finite(r)) return ControllerFault::NonFiniteReference;
  return ControllerFault::Ok;
}

}  // namespace softgrip
