// The one controller interface of softgrip (libfranka style: the loop owns time, the
// controller maps a measurement and a reference to a command). The same object runs in
// simulation (closed-loop simulator) and on the rig (softgrip-rig's RigLoop).
#pragma once

#include <string>
#include <vector>

#include "softgrip/core/controller_types.hpp"

namespace softgrip {

/// Interface of every bending-angle controller. step() must not allocate.
template <int N>
class ControllerT {
 public:
  virtual ~ControllerT() = default;
  /// Forget all internal state (integrators, estimates) and start from this measurement.
  virtual void reset(const MeasurementT<N>& m) = 0;
  /// One control period: returns chamber pressure commands [bar], in [0, p_max].
  /// dt [s] is the time since the previous call (the nominal period on the first call).
  virtual const Vec<N>& step(double dt, const MeasurementT<N>& m, const ReferenceT<N>& r) = 0;
  /// Fault raised by the last step (non-finite input -> zero pressure and a fault).
  virtual ControllerFault fault() const = 0;
  virtual std::string name() const = 0;
  /// Internal signals after the last step (read-only, for logging).
  virtual const SignalSet& signals() const = 0;
  /// Number of segments the controller was built for.
  virtual int n() const = 0;
};

}  // namespace softgrip
