// The shaped-and-locked gripper controller (thesis chapter 7, eqs. 6-24, 6-25, 6-30, 6-31 for
// the locked system, 6-35 to 6-37 for the shaped one, the gripping spring of eq. 6-63; after
// Lee and Li 2007 and Monfaredi, Rezaei and Talebi 2016). Two two-segment fingers; the locked
// system X_L (the tips' midpoint: where the held object is) and the shaped system X_E
// (tip 1 minus tip 2: grasp width and tilt) follow a GripperReference. Blind: it reads both
// fingers' angles (and, optionally, the camera tips m.tips[0], m.tips[1]), never the object.
// Derivation, the Lyapunov function and every deviation from the printed equations:
// docs/control.md, "In-hand manipulation (chapter 7)". In short, with hats dropped:
//
//   x_i    tip i, gripper frame (kinematics with L_hat, or the camera tip carried to now)
//   e_L = X_L - X_Ld,  de_L = (J1 dq1 + J2 dq2)/2 - dX_Ld,  s_L = de_L + lambda_1 e_L
//   e_E = X_E - X_Ed,  de_E =  J1 dq1 - J2 dq2    - dX_Ed,  s_E = de_E + lambda_2 e_E
//   v_ir   tip reference rates S0^-1 [dX_Ld - lambda_1 e_L; dX_Ed - lambda_2 e_E] (accelerations alike)
//   dq_r,i = J_i^+ v_ir,  ddq_r,i = J_i^+ (a_ir - dJ_i dq_r,i),  W_i = J_i^+T Y_d,i
//   T_L = Y_Lr theta_L - kv de_L - kp e_L - F_L                                   (6-24)
//   T_E = Y_Er theta_E - kd s_E - k e_E - F_E - K_s X_E                    (6-35, 6-63)
//   F_i = S0^T [T_L; T_E] (F1 = T_L/2 + T_E, F2 = T_L/2 - T_E),  tau_i = J_i^T F_i,
//   p = clip(tau ./ alpha, 0, p_max)
//   theta_L' = -G_Ld Y_Lr^T s_L,  theta_E' = -G_Ed Y_Er^T s_E                     (6-30, 6-36)
//   F_L' = P_L^-1 s_L,  F_E' = P_E^-1 Pi s_E  (Pi: across the grasp axis when K_s > 0)  (6-31, 6-37)
//   L'   = G_Lk [(kp + lambda_1 kv) Y_Lk^T e_L + k Y_Ek^T e_E       (6-25; camera tips only)
//               + gamma_p sum_i Y_k(q_c,i)^T (x_cam,i - Y_k(q_c,i) L_i)]  (camera prediction)
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "softgrip/control/controller.hpp"
#include "softgrip/control/grasp_sequence.hpp"
#include "softgrip/control/grip_force.hpp"
#include "softgrip/control/gripper_regressors.hpp"
#include "softgrip/control/pressure_allocation.hpp"
#include "softgrip/control/pressure_loop.hpp"
#include "softgrip/control/slip_detector.hpp"
#include "softgrip/control/stiffness_error_fit.hpp"
#include "softgrip/control/tip_estimator.hpp"
#include "softgrip/control/velocity_filter.hpp"
#include "softgrip/model/gripper_frame.hpp"
#include "softgrip/model/regressor.hpp"

namespace softgrip {

/// Gains and settings, SI task space (gripper frame). The defaults are scaled to the thesis
/// finger and a 1 kHz loop (docs/control.md); shapedLockedThesisGains() is Tables 6.1, 6.2.
struct ShapedLockedGains {
  // Locked system (Table 6.1).
  double kp_L = 4.0;       ///< k_p^L [N/m]
  double kv_L = 0.6;       ///< k_v^L [N s/m]
  double lambda_1 = 3.0;   ///< [1/s]: s_L = de_L + lambda_1 e_L
  double Gamma_Lk = 1.0;   ///< length adaptation [m/N]: L' = Gamma_Lk Y_k^T (force-weighted errors)
  double Gamma_Ld = 0.01;  ///< dynamic adaptation of theta_L [(parameter unit)^2 / J]
  double P_L = 1.0;        ///< force estimate: F_L' = s_L / P_L [m/N]
  // Shaped system (Table 6.2).
  double k_E = 1.0;        ///< k [N/m]
  double kd_E = 0.15;      ///< k_d [N s/m]
  double lambda_2 = 3.0;   ///< [1/s]: s_E = de_E + lambda_2 e_E
  double Gamma_Ed = 0.01;  ///< dynamic adaptation of theta_E
  double P_E = 1.0;        ///< force estimate: F_E' = Pi s_E / P_E [m/N]
  // Gripping (eq. 6-63) and sensing.
  double gripping_stiffness = 0.0;  ///< K_s [N/m] (grippingSpringStiffness; 0: no spring)
  bool use_camera_tips = false;     ///< read m.tips[0], m.tips[1]; without them the lengths are not adapted
  /// gamma_p [N/m] of the camera prediction term of the length law (chapter 6's composite
  /// adaptation: it makes Y_k(q) L_hat converge to the camera's tips); 0: eq. 6-25 alone.
  double prediction_gain = 2.0;
  // Projection and numerics.
  double force_limit = 1.0;          ///< |F_L,j|, |F_E,j| <= force_limit [N] (anti-windup)
  double length_min_factor = 0.5, length_max_factor = 2.0;  ///< L_hat in [min, max] L_hat(0)
  double theta_min_factor = 0.1, theta_max_factor = 5.0;    ///< theta_hat in [min, max] theta(0)
  double singularity_damping = 0.005;  ///< mu [m] of the damped inverse J^+ (at the singularity)
  double singularity_band = 0.01;      ///< [m]: damping only where J's smallest singular value is below
  /// The angle-rate filter (no velocity sensor) [Hz]. 50, not the single-finger controllers'
  /// 20: with 20 Hz the rate's lag biases s, and the damping estimates ran to their bound
  /// (12 mm error on the thesis path with the exact model; docs/control.md).
  double velocity_cutoff_hz = 50.0;
  double p_max = 2.0;                  ///< [bar]
  double rate_limit = std::numeric_limits<double>::infinity();  ///< [bar/s], as the rig's
  /// Valve lag T_v [s] of the chambers (0: none, the thesis's plant). With T_v > pressure_loop_time
  /// the command is boosted through the measured chamber pressure (pressure_loop.hpp) so that
  /// the chambers follow the wanted pressure with pressure_loop_time; reads pressures then.
  double valve_lag = 0.0;
  /// Segment 2's valve lag [s] when it differs (the rig: 30 ms for segment 1, 50 ms for the
  /// larger chamber of segment 2); < 0: valve_lag for both segments.
  double valve_lag_segment2 = -1.0;
  /// false: eq. 6-63's spring on the measured X_E; true: its force at the reference X_Ed,
  /// fed forward (the squeeze without a position loop of gain K_s through the valve lag).
  bool gripping_feedforward = false;
  double pressure_loop_time = 0.01;  ///< T_d [s]
  /// false: the boost through the measured chamber pressures; true: the lead
  /// (1 + T_v s) / (1 + T_d s)^2 on the wanted pressure, no pressure reading (pressure_loop.hpp).
  bool pressure_lead = false;
  /// Angle sensor lag T_s [s] (the flex amplifier's RC filter, 1 / (2 pi 30 Hz) = 5.3 ms on the
  /// rig; 0: none, the thesis's plant): the controller uses q_meas + T_s dq_hat.
  double sensor_lag = 0.0;
  // The grip-force law (grip_force.hpp; docs/control.md, "A grip-force law"): instead of
  // eq. 6-63's spring, the squeeze along the grasp axis is set to grip_margin x the need the
  // fingers feel, and the shaped system's position loop acts across the axis only (the width
  // is the object's, not the reference's). Reads the chamber pressures.
  bool regulate_squeeze = false;
  double friction_min = 0.5;       ///< lower bound of the pads' friction coefficient (told)
  double object_mass = 0.0;        ///< [kg] told mass: the prior need while the load builds up; 0: none
  double grip_margin = 1.5;        ///< safety factor on the need (>= 1): the squeeze's floor
  double grip_aim = 1.2;           ///< the target is grip_aim x grip_margin x need (within [1, 1.5])
  double grip_force_min = 0.05;    ///< [N] squeeze floor
  double grip_force_max = 2.0;     ///< [N] the largest squeeze the law asks for
  double load_filter_time = 0.02;  ///< [s] the felt load's low-pass
  double prior_fade_time = 0.5;    ///< [s] the told mass's prior fades out with this
  double disturbance_max = 0.0;    ///< [N] told bound of a sudden force on the tips: its squeeze is kept in reserve
  /// The grasp as a sequence (grasp_sequence.hpp: close on contact, load, hold, place,
  /// release); needs regulate_squeeze. Off: the grasp is already made at the start.
  GraspSequenceSettings sequence;
  /// Slip read from the felt friction use (slip_detector.hpp): raises the squeeze target when
  /// the load outruns the squeeze; needs regulate_squeeze. Off by default.
  SlipDetectorSettings slip;
  GripForceSettings gripSettings() const;
};

/// Tables 6.1 and 6.2 read in SI: locked kp 200 N/m, kv 3 N s/m, Gamma_Lk 0.0325,
/// Gamma_Ld 0.4, P_L 1 m/N, lambda_1 20 1/s; shaped k 100 N/m, kd 5 N s/m, Gamma_Ed 0.4,
/// P_E 1 m/N, lambda_2 20 1/s.
ShapedLockedGains shapedLockedThesisGains();

/// The defaults that hold the chapter-7 grasp on the virtual rig (docs/control.md,
/// "Holding the grasp through the valve lag"): task gains kd_E 2, k_E 4, lambda_2 6,
/// lambda_1 6, kv_L 1.5, the gripping spring fed forward, the valves' 30/50 ms lags led per
/// chamber (pressure_lead, T_d = 1 ms) and the 30 Hz flex filter undone (sensor_lag
/// 2 / (2 pi 30 Hz)). gripping_stiffness stays 0: it is the object's (grippingSpringStiffness).
ShapedLockedGains shapedLockedVirtualRigGains();

/// virtual_rig for a rig whose supervisor limits each valve command's slope (20 bar/s in the
/// examples): the commands keep to rate_limit themselves, the task feedback (kp_L, kv_L, k_E,
/// kd_E) and the shaped adaptation (Gamma_Ed) at a fifth of virtual_rig's, the lead's loop
/// time 3 ms, no flex-lag correction, and the squeeze regulated by the grip-force law, capped
/// at 0.8 N. At virtual_rig's own settings a command held to 20 bar/s loses the object's tilt
/// within 0.5 s (docs/control.md, "Behind a slope limit"); callers set rate_limit to their
/// supervisor's.
ShapedLockedGains shapedLockedSlopeLimitedGains();

/// The presets by name ("default", "thesis", "virtual_rig", "slope_limited"); nullopt for
/// another name.
std::optional<ShapedLockedGains> shapedLockedPreset(const std::string& name);
/// The preset names, in that order.
const std::vector<std::string>& shapedLockedPresetNames();

class ShapedLockedController final : public GripperControllerT {
 public:
  using Vec4 = Eigen::Vector4d;
  using Vec12 = Eigen::Matrix<double, 12, 1>;

  /// estimate1, estimate2: the controller's models of finger 1 (at +x, mirrored) and finger 2;
  /// their lengths are L_hat(0) (and the dynamic regressor's fixed lengths), masses, K, D are
  /// theta_L(0) = theta_E(0), alpha the pressure gains.
  /// @throw std::invalid_argument on a gain of the wrong sign, InvalidParameter on a model.
  ShapedLockedController(const FingerModelT<2>& estimate1, const FingerModelT<2>& estimate2,
                         const GripperFrame& frame, const ShapedLockedGains& gains = ShapedLockedGains());

  void reset(const MeasurementT<4>& m) override;
  const Vec<4>& step(double dt, const MeasurementT<4>& m, const GripperReference& r) override;
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return "shaped-locked"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 4; }
  unsigned reads() const override {
    return kSignalAngles | (use_camera_ ? kSignalTip : 0u) |
           (loop_.readsPressures() || g_.regulate_squeeze ? kSignalPressures : 0u);
  }

  const Vec4& lengthHat() const { return L_hat_; }
  const Vec12& thetaLockedHat() const { return theta_L_; }
  const Vec12& thetaShapedHat() const { return theta_E_; }
  const Vec2& forceLockedHat() const { return F_L_; }
  const Vec2& forceShapedHat() const { return F_E_; }
  const Vec2& lockedError() const { return e_L_; }
  const Vec2& shapedError() const { return e_E_; }
  const Vec2& tip(int i) const { return x_[std::size_t(i)]; }  ///< tip i, gripper frame [m]
  const ShapedLockedGains& gains() const { return g_; }
  const GripForceLaw& grip() const { return grip_; }
  /// The grasp's sequence (its phase is meaningful when gains().sequence.enabled).
  const GraspSequence& sequence() const { return seq_; }
  const SlipDetector& slip() const { return slip_; }
  /// Finger i's stiffness error K - K_0 per segment [N m/rad], fitted in free motion up to
  /// the fit's hold-back before now (zero unless the sequence's pose_baseline is on).
  Vec2 stiffnessError(int i) const { return fit_[std::size_t(i)].stiffnessErrorHeldBack(); }

 private:
  void fingerKinematics(int i, const MeasurementT<4>& m, const Vec4& dq);
  void adapt(double dt, const Vec4& dq);
  Vec2 staticTipForce(int i, const Vec2& tau) const;
  void regulateSqueeze(double dt, const GripperReference& r);
  /// The reference the laws follow: r, with the width the sequence's while it positions it.
  GripperReference sequenced(const GripperReference& r) const;
  void feltTipForces(const MeasurementT<4>& m);
  void followBaseline(double dt);
  Vec2 poseError(std::size_t k) const;
  void advanceSequence(double t, double dt);
  void publishSignals();

  ShapedLockedGains g_;
  GripperFrame frame_;
  bool use_camera_;
  std::array<FingerModelT<2>, 2> model_, kin_;  // dynamics (fixed lengths) and kinematics (L_hat)
  std::array<FingerDataT<2>, 2> data_, kin_data_;
  std::array<TipEstimatorT<2>, 2> tips_;
  std::array<MeasurementT<2>, 2> sub_;  // each finger's part of the measurement, finger frame
  std::array<Vec2, 2> x_, v_, F_;
  std::array<Mat2, 2> J_, dJ_, Jpinv_;  // gripper frame; Jpinv_ = J^+ (damped)
  std::array<Mat26, 2> W_;
  std::array<Vec2, 2> dqr_, ddqr_, sq_;
  Vec4 q_ = Vec4::Zero();  // the angles the laws use (the measured ones, sensor lag undone)
  Vec4 L0_, L_hat_, L_min_, L_max_, tau_;
  Vec12 theta0_, theta_L_, theta_E_, theta_min_, theta_max_;
  Vec2 e_L_ = Vec2::Zero(), de_L_ = Vec2::Zero(), s_L_ = Vec2::Zero();
  Vec2 e_E_ = Vec2::Zero(), de_E_ = Vec2::Zero(), s_E_ = Vec2::Zero();
  Vec2 F_L_ = Vec2::Zero(), F_E_ = Vec2::Zero(), T_L_ = Vec2::Zero(), T_E_ = Vec2::Zero();
  Vec2 grasp_axis_ = Vec2::UnitX(), spring_ = Vec2::Zero();
  std::array<Vec2, 2> static_;  // K_0 q + G_0(q) + D_0 dq per finger: the told model in slow motion [N m]
  GripForceLaw grip_;
  GraspSequence seq_;
  SlipDetector slip_;
  std::array<Vec2, 2> felt_;  // each tip's force the measured pressures make by the told model [N]
  std::array<Vec2, 2> baseline_;  // felt_ in free motion: the told model's error [N] (sequence only)
  std::array<Vec2, 2> joint_felt_;  // alpha p - K_0 q - G_0 - D_0 dq per finger [N m]
  std::array<StiffnessErrorFit, 2> fit_;  // K - K_0 from free motion (pose_baseline)
  std::array<Vec2, 2> touch_rest_;  // baseline at the touch less its stiffness part [N]
  bool baseline_ready_ = false, baseline_in_contact_ = false;
  double baseline_age_ = 0.0;  // [s] since the first sample
  double squeeze_ = 0.0;  // the squeeze the command makes by the told model [N]
  PressureAllocationT<4> alloc_;
  PressureLoopT<4> loop_;
  VelocityFilterT<4> filter_;
  ControllerFault fault_ = ControllerFault::Ok;
  SignalSet signals_;
};

}  // namespace softgrip
