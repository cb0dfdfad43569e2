// The types every layer shares about control (they sit at the bottom, in core, so that the
// plant can produce a measurement without knowing any controller): what a controller sees
// (MeasurementT), what it is asked (ReferenceT), why it commanded zero (ControllerFault), and
// the named values it exposes for logging (SignalSet).
#pragma once

#include <string>
#include <vector>

#include "softgrip/core/types.hpp"

namespace softgrip {

/// What the controller sees each period: the rig's sensor readings after calibration.
template <int N>
struct MeasurementT {
  double t = 0.0;  ///< time since start [s]
  Vec<N> q;        ///< measured bending angles (flex sensors) [rad]
  Vec<N> p;        ///< measured chamber pressures [bar]
  /// Bending rates [rad/s] when a velocity is known (an observer, or a perfect simulation);
  /// the rig has no velocity sensor, so by default (has_dq = false) controllers
  /// differentiate q themselves through their velocity filter.
  Vec<N> dq;
  bool has_dq = false;
};

/// Desired bending angles and their first two time derivatives.
template <int N>
struct ReferenceT {
  Vec<N> q, dq, ddq;  ///< [rad], [rad/s], [rad/s^2]
};

/// Why a controller commanded what it did; the supervisor vents on anything but Ok.
/// On a fault the controller commands zero pressure and leaves its internal state
/// (integrators, estimates, filters) untouched, so one bad sample cannot poison it.
enum class ControllerFault {
  Ok = 0,
  NonFiniteMeasurement,  ///< NaN/inf in m.t, m.q, m.p (or m.dq when has_dq)
  NonFiniteReference,    ///< NaN/inf in r.q, r.dq or r.ddq
  InvalidTimeStep,       ///< dt not finite or <= 0
};

inline const char* toString(ControllerFault f) {
  switch (f) {
    case ControllerFault::Ok: return "ok";
    case ControllerFault::NonFiniteMeasurement: return "non-finite measurement";
    case ControllerFault::NonFiniteReference: return "non-finite reference";
    case ControllerFault::InvalidTimeStep: return "invalid time step";
  }
  return "unknown";
}

/// Named internal signals of a controller (estimates, sliding variable, Lyapunov value...)
/// for logging. The names are fixed at construction; step() only overwrites the values,
/// which were sized once, so reading or writing them never allocates.
class SignalSet {
 public:
  SignalSet() = default;
  explicit SignalSet(std::vector<std::string> names)
      : names_(std::move(names)), values_(Eigen::VectorXd::Zero(Eigen::Index(names_.size()))) {}
  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const Eigen::VectorXd& values() const { return values_; }
  double operator[](int i) const { return values_[i]; }
  double& operator[](int i) { return values_[i]; }
  void clear() { values_.setZero(); }
  /// Index of a signal by name, -1 when there is none (not for the hot path).
  int index(const std::string& name) const {
    for (int i = 0; i < size(); ++i)
      if (names_[std::size_t(i)] == name) return i;
    return -1;
  }
  /// Write `count` consecutive values starting at `first` (no allocation).
  template <class Derived>
  void set(int first, const Eigen::MatrixBase<Derived>& v) {
    values_.segment(first, v.size()) = v;
  }

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd values_;
};

}  // namespace softgrip
