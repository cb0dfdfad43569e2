// Shared helpers of the control tests.
#pragma once

#include <cmath>
#include <limits>

#include "softgrip/control.hpp"
#include "softgrip/plant/ideal_rig.hpp"
#include "softgrip/model.hpp"
#include "../heap_allocations.hpp"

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

/// Heap allocations during 200 steps of c (after reset) on a measurement that moves through
/// the reference, alternates between filtered and given velocity, and contains one non-finite
/// sample (the fault path), so every branch of step() runs. Works for N = 2 and Dynamic.
template <int N>
long allocationsInSteps(ControllerT<N>& c) {
  const int n = c.n();
  MeasurementT<N> m;
  m.q = Vec<N>::Constant(n, 0.1);
  m.p = Vec<N>::Zero(n);
  m.dq = Vec<N>::Zero(n);
  const ReferenceT<N> r{Vec<N>::Constant(n, 0.8), Vec<N>::Constant(n, 0.1), Vec<N>::Zero(n)};
  c.reset(m);
  return heapAllocationsDuring([&] {
    for (int k = 0; k < 200; ++k) {
      m.t = k * 1e-3;
      for (int i = 0; i < n; ++i) m.q[i] = 0.8 + 0.9 * std::sin(0.05 * k + i);
      m.has_dq = (k % 2 == 0);
      if (k == 150) m.q[0] = std::numeric_limits<double>::quiet_NaN();
      c.step(1e-3, m, r);
    }
  });
}

inline double rms(const Eigen::VectorXd& e) { return std::sqrt(e.squaredNorm() / e.size()); }

}  // namespace softgrip::test
