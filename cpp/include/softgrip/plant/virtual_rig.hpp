// VirtualRigT: the simulated test rig that stands in for hardware (docs/virtual_rig.md).
//
// Each sample period (1/sample_rate) the rig
//   1. moves every chamber pressure towards its held valve command: first-order lag with
//      time constant tau_i, slew-limited to rate_limit, saturated to [0, p_max];
//   2. integrates the *true* finger (eq. 3-19) with ROS2 (default) or sub-stepped RK4, the tip
//      feeling the penalty contact of a compliant obstacle and of a load cell and an external
//      force profile, the finger deflecting quasi-statically at its base and at the junction
//      under the tip's moment (chapter 6);
//   3. samples the sensors: flex angle = angle delayed by flex_delay + white noise ->
//      flex_order first-order low-pass sections (default one at 30 Hz: the LM324N
//      amplifier's filter) -> ADC quantisation, the sensor's offset, scale, backlash and drift
//      before the noise when configured; pressure = pressure (+ offset) + noise; the load cell's
//      force + noise; and, when the camera is on, captures and releases camera frames of the
//      tip (rate, latency, noise, lost frames) into the measurement's TipSample.
// The truth model may differ from the one a controller or identifier uses (that is the point).
// Noise comes from one seeded generator: the same seed and commands give the same log.
// advance() does not allocate (all buffers are sized in the constructor).
#pragma once

#include <limits>

#include <random>
#include <vector>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/model.hpp"
#include "softgrip/plant/virtual_rig_config.hpp"

namespace softgrip {

/// An extra force on the fingertip from outside the rig (the held object of a GripperRig),
/// evaluated at every integrator stage of a sub-step. Finger base frame, deflected tip.
class TipForceField {
 public:
  /// Force on the tip [N] at tip position w [m] moving at v [m/s].
  virtual Vec2 force(const Vec2& w, const Vec2& v) const = 0;
  /// -d force/d w [N/m] and -d force/d v [N s/m] at w, for ROS2's W matrix (zero is always
  /// correct; the true values keep a stiff contact stable at long steps).
  virtual void jacobians(const Vec2& w, Mat2& stiffness, Mat2& damping) const = 0;

 protected:
  ~TipForceField() = default;
};

template <int N>
class VirtualRigT {
 public:
  /// @throw InvalidRigConfig naming the key of a bad config value.
  VirtualRigT(const FingerModelT<N>& truth, const VirtualRigConfig& cfg);

  /// Rest at bending angles q0 [rad], t = 0, chamber pressures and commands 0, sensor
  /// filters settled on q0; the noise generator restarts from cfg.seed.
  void reset(const Vec<N>& q0);
  /// The same, but the chambers start at p0 [bar] (clamped like a command) and the valves
  /// hold p0: a finger that starts pressurised (a grasp already made, GripperRig).
  void reset(const Vec<N>& q0, const Vec<N>& p0);
  /// Valve command [bar] (clamped to [0, p_max] like the valve), held until the next call.
  void setCommand(const Vec<N>& p_cmd);
  /// One sample period: integrator sub-steps and pneumatics, then a new sensor reading.
  /// Exactly subStep(s) for s = 0 .. substeps() - 1, then endPeriod().
  void advance();
  /// advance() in pieces, for a plant that couples this finger to other bodies between
  /// sub-steps (GripperRig): sub-step s (0-based) of the current period, the tip also feeling
  /// `field` (none: nullptr, bit-identical to advance()'s sub-step).
  void subStep(int s, const TipForceField* field = nullptr);
  /// Ends the period after its sub-steps: the clock moves on and the sensors sample.
  void endPeriod();

  /// Latest sensor reading (t [s], flex angle q [rad], pressure p [bar], camera tip sample).
  const MeasurementT<N>& measurement() const { return meas_; }
  /// What the measurement carries: angles and pressures, and the tip when the camera is on.
  unsigned provides() const {
    return kSignalAngles | kSignalPressures | (cfg_.camera.enabled ? unsigned(kSignalTip) : 0u);
  }
  /// Load cell reading: the normal force on its face + noise [N] (0 + noise when no contact).
  double loadCellReading() const { return cell_reading_; }

  // --- truth, for analysis ----------------------------------------------------------------
  double time() const { return t_; }
  const Vec<N>& q() const { return x_.q; }
  const Vec<N>& dq() const { return x_.dq; }
  const Vec<N>& chamberPressure() const { return p_; }
  const Vec<N>& command() const { return p_cmd_; }
  /// Fingertip [m] in the base frame, with the base and junction deflections.
  Vec2 tip() const;
  /// Fingertip velocity [m/s] in the base frame (the deflections held: beta has no rate).
  Vec2 tipVelocity() const;
  /// tip() and tipVelocity() from one kinematics evaluation.
  void tipState(Vec2& position, Vec2& velocity) const;
  /// Total external force on the tip (obstacle + profile + field) [N], base frame, last sub-step.
  Vec2 tipForce() const { return f_tip_; }
  /// Base deflection beta_0 [rad] (0 unless base_compliance > 0).
  double baseDeflection() const { return beta_; }
  /// Junction deflection beta_1 [rad] (0 unless junction_compliance > 0).
  double junctionDeflection() const { return beta1_; }
  /// True normal force on the load cell's face [N] (>= 0), last sub-step.
  double loadCellForce() const { return f_cell_; }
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
  /// A half-plane the tip can press into (the obstacle, the load cell's face).
  struct Face {
    bool enabled = false;
    Vec2 point = Vec2::Zero(), normal = Vec2(-1.0, 0.0);
    double stiffness = 0.0, damping = 0.0;
    /// Penetration of a tip at w [m] (> 0: in contact).
    double depth(const Vec2& w) const { return -normal.dot(w - point); }
    /// Normal force magnitude on a tip at w moving at v [N] (>= 0).
    double force(const Vec2& w, const Vec2& v) const {
      const double d = depth(w);
      return enabled && d > 0.0 ? std::max(0.0, stiffness * d - damping * normal.dot(v)) : 0.0;
    }
  };
  void updatePressure(double h);
  Vec2 externalForce(double t) const;
  /// Tip [m] of the deflected finger for a PCC tip (undeflected frame) and junction e1.
  Vec2 deflect(const Vec2& tip_pcc, const Vec2& e1) const;
  /// Junction (end of segment 1) in the undeflected frame, from data_'s kinematics.
  Vec2 junction() const;
  /// beta_0, beta_1 in quasi-static balance with the tip force (external f_ext and faces).
  void updateDeflection(const Vec2& f_ext);
  void sample();
  /// Flex channel i's reading of the (delayed) angle `seen` before noise: offset, drift,
  /// scale and backlash (VirtualRigConfig's sensor errors); advances the backlash.
  double flexSensor(int i, double seen);
  void sampleCamera();

  FingerModelT<N> truth_;
  VirtualRigConfig cfg_;
  mutable FingerDataT<N> data_;  // workspace (tip() is const)
  Rk4T<N> rk4_;
  Ros2T<N> ros2_;
  FingerStateT<N> x_;
  Vec<N> p_, p_mid_, p_cmd_, tau_;
  Vec<N> valve_gain_;  ///< each valve's step factor for a sub-step of valve_h_ [s]
  double valve_h_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd flex_state_;  // (flex_order, n): state of each filter section
  Eigen::MatrixXd delay_line_;  // (floor(delay/T) + 2, n) ring of true angles
  double delay_samples_ = 0.0;  // flex_delay in sample periods
  Vec<N> play_;                 // output of each flex sensor's backlash [rad]
  bool sensor_errors_ = false;  // cfg_.hasSensorErrors(): off, the ideal sensor's arithmetic
  Vec<N> flex_override_, p_override_;
  Eigen::Matrix<bool, N, 1> has_flex_override_, has_p_override_;
  MeasurementT<N> meas_;
  double t_ = 0.0, beta_ = 0.0, beta1_ = 0.0;
  Vec2 f_tip_ = Vec2::Zero();
  Vec2 f_field_ = Vec2::Zero();  // the TipForceField's share of f_tip_, last stage
  double f_cell_ = 0.0, cell_reading_ = 0.0;
  Face obstacle_, cell_;
  int substeps_ = 1;
  long long step_count_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  // camera: frames captured and not yet released (a ring sized in the constructor)
  std::vector<TipSample> camera_queue_;
  std::size_t camera_head_ = 0, camera_count_ = 0;
  std::uint32_t camera_frame_ = 0;  // index of the next frame to capture
  std::mt19937_64 camera_rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> camera_gauss_{0.0, 1.0};  // its own: the pair cache is per object
};

using VirtualRig = VirtualRigT<Dynamic>;
using VirtualRig2 = VirtualRigT<2>;

extern template class VirtualRigT<2>;
extern template class VirtualRigT<Dynamic>;

}  // namespace softgrip
