// Per-segment PID on the bending angle (thesis section 5.3, Table 4.2), the benchmark the
// adaptive-sliding controller is compared against.
//
//   e_i   = q_d,i - q_i                                   [rad]
//   tau_i = kp_i e_i + ki_i int e_i dt + kd_i (dq_d,i - dq_hat_i)   [N m]
//   p_i   = clip(tau_i / alpha_hat_i, 0, p_max)           [bar]
//
// The derivative acts on the filtered measured rate dq_hat (VelocityFilterT) against the
// reference's analytic rate dq_d, so no noise is differentiated raw and a reference step gives
// no derivative kick beyond dq_d itself. Anti-windup by conditional integration: while a
// segment's command is clipped, its integrator holds whenever integrating would push the
// command further into the bound.
//
// Table 4.2 lists kp 0.03, kI 1.2, kd1 0.004, kd2 0.0005 without defining kd1/kd2. The PID
// experiments give each segment its own reference, and one kp and kI for both segments, so we
// read kd1 and kd2 as the derivative gains of segment 1 (upper, carrying segment 2's weight)
// and segment 2 (lower, lighter): kd = (0.004, 0.0005) N m s/rad. The gains act on torque
// (N m per rad), converted to pressure by alpha_hat like every softgrip controller.
#pragma once

#include <limits>

#include "softgrip/control/controller.hpp"
#include "softgrip/control/pressure_allocation.hpp"
#include "softgrip/control/velocity_filter.hpp"

namespace softgrip {

/// Gains and settings. A vector of size 1 applies to every segment.
struct PidGains {
  Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 0.03);   ///< [N m/rad]
  Eigen::VectorXd ki = Eigen::VectorXd::Constant(1, 1.2);    ///< [N m/(rad s)]
  Eigen::VectorXd kd = (Eigen::VectorXd(2) << 0.004, 0.0005).finished();  ///< [N m s/rad]
  double velocity_cutoff_hz = 20.0;  ///< corner of the derivative filter [Hz]
  double p_max = 2.0;                ///< upper pressure limit [bar]
  /// Slope limit of the command [bar/s] (the rig's safety.rate_limit_bar_per_s), so that the
  /// integrator holds while it binds; infinity: none (the default).
  double rate_limit = std::numeric_limits<double>::infinity();
};

template <int N>
class PidControllerT final : public ControllerT<N> {
 public:
  /// alpha_hat [N m/bar]: the pressure-to-torque gains the allocation divides by (n entries).
  /// @throw std::invalid_argument on a gain vector of the wrong size or a negative gain.
  PidControllerT(const Vec<N>& alpha_hat, const PidGains& gains = PidGains());

  void reset(const MeasurementT<N>& m) override;
  const Vec<N>& step(double dt, const MeasurementT<N>& m, const ReferenceT<N>& r) override;
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return "pid"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return int(kp_.size()); }

  const Vec<N>& integral() const { return integral_; }  ///< int e dt [rad s]
  const Vec<N>& torque() const { return tau_; }         ///< last commanded torque [N m]

 private:
  Vec<N> kp_, ki_, kd_;
  PressureAllocationT<N> alloc_;
  VelocityFilterT<N> filter_;
  Vec<N> integral_, tau_, e_, de_;
  ControllerFault fault_ = ControllerFault::Ok;
  SignalSet signals_;
};

using PidController2 = PidControllerT<2>;
using PidController = PidControllerT<Dynamic>;

extern template class PidControllerT<2>;
extern template class PidControllerT<Dynamic>;

/// Expand a gain vector of size 1 or n to n entries.
/// @throw std::invalid_argument "<what>: expected 1 or n entries >= 0".
Eigen::VectorXd broadcastGain(const Eigen::VectorXd& g, int n, const char* what);

}  // namespace softgrip
