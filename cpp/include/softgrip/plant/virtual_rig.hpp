// VirtualRigT: the simulated test rig that stands in for hardware (docs/virtual_rig.md).
//
// Each sample period (1/sample_rate) the rig
//   1. moves every chamber pressure towards its held valve command: first-order lag with
//      time constant tau_i, slew-limited to rate_limit, saturated to [0, p_max];
//   2. integrates the *true* finger (eq. 3-19) with sub-stepped RK4, the tip feeling the
//      penalty contact of a compliant obstacle and an external force profile;
//   3. samples the sensors: flex angle = angle delayed by flex_delay + white noise ->
//      flex_order first-order low-pass sections (default one at 30 Hz: the LM324N
//      amplifier's filter) -> ADC quantisation; pressure = pressure + noise.
// The truth model may differ from the one a controller or identifier uses (that is the point).
// Noise comes from one seeded generator: the same seed and commands give the same log.
// advance() does not allocate (all buffers are sized in the constructor).
#pragma once

#include <random>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/model.hpp"
#include "softgrip/plant/virtual_rig_config.hpp"

namespace softgrip {

template <int N>
class VirtualRigT {
 public:
  /// @throw InvalidRigConfig naming the key of a bad config value.
  VirtualRigT(const FingerModelT<N>& truth, const VirtualRigConfig& cfg);

  /// Rest at bending angles q0 [rad], t = 0, chamber pressures and commands 0, sensor
  /// filters settled on q0; the noise generator restarts from cfg.seed.
  void reset(const Vec<N>& q0);
  /// Valve command [bar] (clamped to [0, p_max] like the valve), held until the next call.
  void setCommand(const Vec<N>& p_cmd);
  /// One sample period: sub-stepped RK4 and pneumatics, then a new sensor reading.
  void advance();

  /// Latest sensor reading (t [s], flex angle q [rad], pressure p [bar]).
  const MeasurementT<N>& measurement() const { return meas_; }

  // --- truth, for analysis ----------------------------------------------------------------
  double time() const { return t_; }
  const Vec<N>& q() const { return x_.q; }
  const Vec<N>& dq() const { return x_.dq; }
  const Vec<N>& chamberPressure() const { return p_; }
  const Vec<N>& command() const { return p_cmd_; }
  /// Fingertip [m] in the base frame (turned by the base deflection beta when enabled).
  Vec2 tip() const;
  /// Total external force on the tip (obstacle + profile) [N], base frame, last sub-step.
  Vec2 tipForce() const { return f_tip_; }
  /// Base deflection beta [rad] (0 unless base_compliance > 0).
  double baseDeflection() const { return beta_; }
  /// Integrator sub-steps per sample in use.
  int substeps() const { return substeps_; }

  const VirtualRigConfig& config() const { return cfg_; }
  const FingerModelT<N>& truth() const { return truth_; }

  // --- fault injection (sensor tests) ------------------------------------------------------
  /// From the next reading on, flex channel i reads `value` (NaN, out of range...).
  void overrideFlex(int i, double value);
  /// From the next reading on, pressure channel i reads `value`.
  void overridePressure(int i, double value);
  void clearOverrides();

 private:
  void updatePressure(double h);
  Vec2 externalForce(double t) const;
  /// Is the tip inside the obstacle at the current state? (R: base deflection rotation)
  bool inContact(const Mat2& R) const;
  void sample();

  FingerModelT<N> truth_;
  VirtualRigConfig cfg_;
  mutable FingerDataT<N> data_;  // workspace (tip() is const)
  Rk4T<N> rk4_;
  Ros2T<N> ros2_;
  FingerStateT<N> x_;
  Vec<N> p_, p_mid_, p_cmd_, tau_;
  Eigen::MatrixXd flex_state_;  // (flex_order, n): state of each filter section
  Eigen::MatrixXd delay_line_;  // (floor(delay/T) + 2, n) ring of true angles
  double delay_samples_ = 0.0;  // flex_delay in sample periods
  Vec<N> flex_override_, p_override_;
  Eigen::Matrix<bool, N, 1> has_flex_override_, has_p_override_;
  MeasurementT<N> meas_;
  double t_ = 0.0, beta_ = 0.0;
  Vec2 f_tip_ = Vec2::Zero();
  Vec2 normal_ = Vec2(-1.0, 0.0);
  int substeps_ = 1;
  long long step_count_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

using VirtualRig = VirtualRigT<Dynamic>;
using VirtualRig2 = VirtualRigT<2>;

extern template class VirtualRigT<2>;
extern template class VirtualRigT<Dynamic>;

}  // namespace softgrip
