// The input checks every controller makes before touching its state: a non-finite sample
// (a broken flex sensor wire, a NaN from a calibration) must become zero pressure and a
// reported fault, never a NaN command.
#pragma once

#include <cmath>

#include "softgrip/control/controller.hpp"

namespace softgrip {

/// False when a valid tip of any finger has a non-finite time or position (an invalid one is
/// not checked: no controller uses it).
inline bool validTipsFinite(const std::array<TipSample, kMaxFingers>& tips) {
  for (const TipSample& s : tips)
    if (s.valid && !(std::isfinite(s.t) && s.x.allFinite())) return false;
  return true;
}

/// dt, the measurement (t, q, p, dq when present, every finger's tip when valid) and the
/// reference of either space.
template <int N, class Reference>
ControllerFault checkControllerInputs(double dt, const MeasurementT<N>& m, const Reference& r) {
  if (!std::isfinite(dt) || !(dt > 0.0)) return ControllerFault::InvalidTimeStep;
  if (!std::isfinite(m.t) || !m.q.allFinite() || !m.p.allFinite() ||
      (m.has_dq && !m.dq.allFinite()) ||
      !validTipsFinite(m.tips))
    return ControllerFault::NonFiniteMeasurement;
  if (!ReferenceTraits<Reference>::finite(r)) return ControllerFault::NonFiniteReference;
  return ControllerFault::Ok;
}

}  // namespace softgrip
