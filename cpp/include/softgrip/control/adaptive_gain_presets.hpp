// Named gain sets of the adaptive-sliding controller (docs/control.md, "Adaptation gains
// scaled to the finger"):
//   "thesis"      Table 4.1: one scalar Ld = 0.001 for every parameter, no robust modification
//                 (what chapter 5 of `softgrip reproduce` runs);
//   "normalised"  Ld_j = gamma u_j^2 per parameter, u_j the uncertainty of estimate j (from an
//                 identification's standard error, or a fraction of the estimate; for the
//                 damping plus K_hat times a valve lag), a projection box of 10 u around the
//                 estimate, a dead zone on s, sigma-modification of F_hat, the composite
//                 (prediction-error, least-squares) law on the measured chamber pressure,
//                 and the valve lag led out of the command with T_v estimated online.
// Why per parameter: theta_d = [masses, K, D] spans 0.003 to 0.1 in its own units, and the
// gradient law moves theta_j at Ld_j Y_j^T s. With one Ld the relative rate of parameter j
// scales with 1/theta_j: D (0.003) moves ~20x faster than K (0.07) relative to its size.
// Writing theta_j = theta_j(0) + u_j d_j, the law in the normalised coordinates d is
// d' = -gamma (u .* Y)^T s, where (u_j Y_j) is the torque [N m] that an error of one u_j in
// parameter j causes: every parameter is then adapted by the torque its uncertainty explains.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/model/regressor.hpp"

namespace softgrip {

/// How the normalised preset turns estimates (and standard errors) into gains.
struct AdaptationScaling {
  /// gamma [1/J]: rate of the normalised law d' = -gamma (u .* Y)^T s.
  double gamma = 30.0;
  /// u_j of an estimate without a standard error, as a fraction of |theta_j(0)|.
  double prior_fraction = 0.3;
  /// With a standard error sigma_j: u_j = max(stderr_multiple sigma_j, min_fraction |theta_j(0)|).
  /// The floor keeps adapting when an identification reports a (possibly optimistic) tiny
  /// standard error: the model can be biased by more than its noise-only error bars.
  double stderr_multiple = 3.0;
  double min_fraction = 0.1;
  /// Valve lag the damping uncertainty allows for [s]: a torque command K q that reaches the
  /// finger tau_lag later acts as K q - K tau_lag dq, so the damping the controller needs is
  /// D + K tau_lag, not the physical D (docs/control.md): u_D,i += K_hat_i lag_time.
  double lag_time = 0.05;
  /// Box of the projection: theta_max_j = theta_j(0) + box_multiple u_j (theta_min = 0).
  double box_multiple = 10.0;
  /// Dead zone on s [rad/s]: a few times the noise of s on a rig with ~3 mrad flex noise.
  double s_dead_zone = 0.02;
  /// Sigma-modification rate [1/s] (time constant 1/leakage towards theta_hat(0)). 0 with the
  /// composite law: its forgetting towards the prior information already bounds the
  /// estimate, and a leak towards a wrong start would pull a well-excited estimate back by
  /// leakage / (leakage + forgetting) of its start error (measured: 1/6 at 0.01 and 0.05).
  double leakage = 0.0;
  /// Sigma-modification of the force estimate towards 0 [1/s].
  double force_leakage = 0.2;
  /// Composite law: weight R [rad/(N m s)] of the prediction error and forgetting [1/s]. R only
  /// sets how fast the data outweigh the prior diag(1/Ld): at 5e4 the stiffness and damping
  /// are learnt within a second or two of motion.
  double composite_weight = 5e4;
  double forgetting = 0.05;
  /// Contact guard [rad] (AdaptiveSlidingGains::contact_residual). A guard this loose lets an
  /// estimate 30 % off learn (a tighter one refuses the very residual that teaches it) and
  /// still refuses the largest contact residuals; docs/control.md, "Adaptation in contact".
  double contact_residual = 0.3;
  /// Start value of the valve lag the lead compensates [s]; estimated online from there.
  double valve_lag = 0.05;
};

/// Names adaptiveGainsPreset accepts.
inline const char* adaptivePresetNames() { return "thesis, normalised"; }

/// Uncertainty u (3n, order masses, K, D) of the controller's initial estimate, plus the lag
/// term on the damping entries. theta_std:
/// empty, or 3n standard errors in the same order, where an entry that is not finite and
/// positive means "unknown" (an identification reports none for the measured masses).
/// @throw std::invalid_argument on a wrong size or an estimate of 0 without a standard error.
template <int N>
Eigen::VectorXd adaptationUncertainty(const FingerModelT<N>& estimate,
                                      const Eigen::VectorXd& theta_std = Eigen::VectorXd(),
                                      const AdaptationScaling& s = AdaptationScaling()) {
  const Eigen::VectorXd theta0 = dynamicParameters(estimate);
  const Eigen::Index m = theta0.size();
  if (theta_std.size() != 0 && theta_std.size() != m)
    throw std::invalid_argument("adaptation standard errors: expected 0 or " + std::to_string(m) +
                                " entries (masses, K, D), got " + std::to_string(theta_std.size()));
  Eigen::VectorXd u(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double mag = std::abs(theta0[j]);
    const bool known = theta_std.size() != 0 && std::isfinite(theta_std[j]) && theta_std[j] > 0.0;
    u[j] = known ? std::max(s.stderr_multiple * theta_std[j], s.min_fraction * mag)
                 : s.prior_fraction * mag;
  }
  const Eigen::Index n = m / 3;
  for (Eigen::Index i = 0; i < n; ++i) u[2 * n + i] += std::abs(theta0[n + i]) * s.lag_time;
  for (Eigen::Index j = 0; j < m; ++j)
    if (!(u[j] > 0.0))
      throw std::invalid_argument("adaptation scale of parameter " + std::to_string(j) +
                                  ": the estimate is 0 and has no standard error");
  return u;
}

/// The gains of a named preset for this estimate (the finger the controller starts from).
/// theta_std: see adaptationUncertainty (ignored by "thesis").
/// @throw std::invalid_argument for an unknown name (listing the known ones).
template <int N>
AdaptiveSlidingGains adaptiveGainsPreset(const std::string& name, const FingerModelT<N>& estimate,
                                         const Eigen::VectorXd& theta_std = Eigen::VectorXd(),
                                         const AdaptationScaling& s = AdaptationScaling()) {
  AdaptiveSlidingGains g;  // Table 4.1
  if (name == "thesis") return g;
  if (name != "normalised")
    throw std::invalid_argument("adaptive preset '" + name + "': unknown; expected one of " +
                                std::string(adaptivePresetNames()));
  const Eigen::VectorXd u = adaptationUncertainty(estimate, theta_std, s);
  g.Ld = s.gamma * u.cwiseAbs2();
  g.theta_max = dynamicParameters(estimate) + s.box_multiple * u;
  g.s_dead_zone = Eigen::VectorXd::Constant(1, s.s_dead_zone);
  g.leakage = s.leakage;
  g.force_leakage = s.force_leakage;
  g.composite_weight = s.composite_weight;
  g.forgetting = s.forgetting;
  g.contact_residual = s.contact_residual;
  g.valve_lag = Eigen::VectorXd::Constant(1, s.valve_lag);
  g.estimate_valve_lag = s.valve_lag > 0.0;
  return g;
}

}  // namespace softgrip
