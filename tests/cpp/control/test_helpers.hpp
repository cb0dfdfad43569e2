// Shared helpers of the control tests.
#pragma once

#include <limits>

#include "softgrip/control.hpp"
#include "softgrip/model.hpp"

namespace softgrip::test {

inline MeasurementT<2> measurement(double t, const Vec2& q, const Vec2* dq = nullptr) {
  MeasurementT<2> m;
  m.t = t;
  m.q = q;
  m.p = Vec2::Zero();
  if (dq) {
    m.dq = *dq;
    m.has_dq = true;
  } else {
    m.dq = Vec2::Zero();
  }
  return m;
}

inline ReferenceT<2> reference(const Vec2& q, const Vec2& dq = Vec2::Zero(),
                               const Vec2& ddq = Vec2::Zero()) {
  return {q, dq, ddq};
}

/// The thesis finger with masses, stiffness and damping scaled by `factor` (a wrong estimate).
inline FingerModel2 scaledEstimate(double factor) {
  FingerModel2 m = FingerModel2::thesis();
  m.mass *= factor;
  m.stiffness *= factor;
  m.damping *= factor;
  return m;
}

inline double rms(const Eigen::VectorXd& e) { return std::sqrt(e.squaredNorm() / e.size()); }

}  // namespace softgrip::test
