// The controllers' gains as settings tables (core/settings.hpp): every gains struct declares
// its fields once here -- name, unit, bounds, one line of doc; the default is the struct's
// member initialiser (or a preset's: a preset gives the values, keys override them). From
// these come the rig's [controller.*] and [gripper.shaped_locked] readers (apps/rig_config.cpp),
// the Python gains dicts (bindings), the sweep's controller keys and docs/rig.md's key tables.
//
// Names are the structs' members in SI; where softgrip-rig's TOML has always written a key in
// another unit ("valve_lag_ms") the field says so (inFile), and fields the host sets (p_max
// from the segments, the slope limit from [safety]) say why a file may not (setByHost).
#pragma once

#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/cartesian_adaptive_controller.hpp"
#include "softgrip/control/cartesian_fl_controller.hpp"
#include "softgrip/control/constant_pressure_controller.hpp"
#include "softgrip/control/pid_controller.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"
#include "softgrip/control/tip_load_observer.hpp"
#include "softgrip/core/settings.hpp"

namespace softgrip {

namespace controller_settings {
inline const char* kPMaxBy = "set by the rig from its segments' p_max_bar";
inline const char* kSlopeBy = "set by the rig from safety.rate_limit_bar_per_s";

// p_max and the slope limit: every controller has them, the rig sets them.
template <class S>
settings::Field<S> pMax(double S::*m) {
  return settings::number<S>("p_max", m, "bar", settings::positive(), "upper pressure limit of the commands")
      .setByHost(kPMaxBy);
}
template <class S>
settings::Field<S> rateLimit(double S::*m) {
  return settings::number<S>("rate_limit", m, "bar/s", settings::positive(),
                             "slope limit of the command the law holds to (inf: none)")
      .orInfinity()
      .setByHost(kSlopeBy);
}
}  // namespace controller_settings

inline const settings::Table<PidGains>& pidSettings() {
  using namespace settings;
  using G = PidGains;
  static const Table<G> t{
      vector("kp", &G::kp, "N m/rad", nonNegative(), "proportional gain (Table 4.2)").perSegment(),
      vector("ki", &G::ki, "N m/(rad s)", nonNegative(), "integral gain").perSegment(),
      vector("kd", &G::kd, "N m s/rad", nonNegative(), "derivative gain").perSegment(),
      number("velocity_cutoff_hz", &G::velocity_cutoff_hz, "Hz", positive(), "corner of the derivative filter"),
      controller_settings::pMax(&G::p_max),
      controller_settings::rateLimit(&G::rate_limit),
  };
  return t;
}

inline const settings::Table<AdaptiveSlidingGains>& adaptiveSlidingSettings() {
  using namespace settings;
  using G = AdaptiveSlidingGains;
  static const Table<G> t{
      vector("Kv", &G::Kv, "N m s/rad", nonNegative(), "sliding-surface gain (Table 4.1)").perSegment(),
      vector("Kp", &G::Kp, "N m/rad", nonNegative(), "position gain").perSegment(),
      vector("Lambda", &G::Lambda, "1/s", nonNegative(), "s = de + Lambda e").perSegment(),
      vector("Ld", &G::Ld, "", nonNegative(), "parameter adaptation gain: 1 or 3n (masses, K, D)"),
      vector("force_gain", &G::force_gain, "N/m", nonNegative(), "force adaptation gain P^-1, 1 or 2 entries").atMost(2),
      vector("s_dead_zone", &G::s_dead_zone, "rad/s", nonNegative(), "dead zone of the adaptation on s").perSegment(),
      number("leakage", &G::leakage, "1/s", nonNegative(), "sigma-modification towards theta_hat(0)"),
      number("force_leakage", &G::force_leakage, "1/s", nonNegative(), "sigma-modification of the force estimate"),
      flag("adapt_parameters", &G::adapt_parameters, "adapt masses, stiffness and damping"),
      flag("estimate_force", &G::estimate_force, "estimate the tip force"),
      number("force_limit", &G::force_limit, "N", nonNegative(), "bound of each force estimate component")
          .inFile("force_limit_N", "N", 1.0),
      vector("theta_min", &G::theta_min, "", nonNegative(), "lower bounds of theta_hat (3n; empty: 0)"),
      vector("theta_max", &G::theta_max, "", nonNegative(), "upper bounds (3n; empty: theta_max_factor x start)"),
      number("theta_max_factor", &G::theta_max_factor, "", positive(), "upper bound as a multiple of theta_hat(0)"),
      number("velocity_cutoff_hz", &G::velocity_cutoff_hz, "Hz", positive(), "corner of the velocity filter"),
      controller_settings::pMax(&G::p_max),
      controller_settings::rateLimit(&G::rate_limit),
      number("composite_weight", &G::composite_weight, "rad/(N m s)", nonNegative(),
             "weight R of the prediction error in the composite law (0: off)"),
      number("contact_residual", &G::contact_residual, "rad", nonNegative(),
             "the composite law skips periods whose residual exceeds this x K(0) (0: never)"),
      number("forgetting", &G::forgetting, "1/s", nonNegative(), "forgetting of the least-squares information"),
      number("prediction_cutoff_hz", &G::prediction_cutoff_hz, "Hz", positive(), "corner of the prediction filter"),
      number("sensor_lag", &G::sensor_lag, "s", closed(0.0, 1.0), "the flex chain's lag, matched on the pressure")
          .inFile("sensor_lag_ms", "ms", 1e-3),
      vector("valve_lag", &G::valve_lag, "s", closed(0.0, 1.0), "valve lag T_v the lead undoes (0: none)")
          .perSegment()
          .inFile("valve_lag_ms", "ms", 1e-3),
      number("pressure_loop_time", &G::pressure_loop_time, "s", closed(1e-6, 1.0), "time constant T_d of the lead")
          .inFile("pressure_loop_time_ms", "ms", 1e-3),
      flag("estimate_valve_lag", &G::estimate_valve_lag, "estimate T_v online (needs a start value > 0)"),
      number("valve_slew_limit", &G::valve_slew_limit, "bar/s", positive(), "samples at it are left out of the lag estimate"),
  };
  return t;
}

inline const settings::Table<TipLoadObserverSettings>& tipLoadObserverTable() {
  using namespace settings;
  using O = TipLoadObserverSettings;
  static const Table<O> t{
      vec2("compliance", &O::compliance, "rad/(N m)", closed(0.0, 100.0), "base, junction compliance (0: force not seen)")
          .inFile("compliance_rad_per_N_m", "rad/(N m)", 1.0),
      number("camera_noise", &O::camera_noise, "m", closed(1e-7, 0.1), "std per axis of a camera tip")
          .inFile("camera_noise_mm", "mm", 1e-3),
      number("length_prior", &O::length_prior, "", positive(), "std of L_hat(0), relative"),
      number("length_walk", &O::length_walk, "m/sqrt(s)", positive(), "random walk of the lengths"),
      number("force_prior", &O::force_prior, "N", positive(), "std of f_hat(0) = 0"),
      number("force_walk", &O::force_walk, "N/sqrt(s)", positive(), "slow drift of the force"),
      number("force_jump", &O::force_jump, "N", positive(), "std added to the force on a jump"),
      number("jump_gate", &O::jump_gate, "", closed(1e-3, 1e6), "NIS above which a sample may be a jump"),
      integer("jump_confirm", &O::jump_confirm, closed(1, 1000), "samples above the gate that make a jump"),
      number("timing_noise", &O::timing_noise, "s", closed(0.0, 1.0), "std of a sample's timing against the angles")
          .inFile("timing_noise_ms", "ms", 1e-3),
  };
  return t;
}

inline const settings::Table<CartesianAdaptiveGains>& cartesianAdaptiveSettings() {
  using namespace settings;
  using G = CartesianAdaptiveGains;
  static const Table<G> t{
      number("Kp", &G::Kp, "N/m", closed(0.0, 1e4), "task stiffness"),
      number("Kv", &G::Kv, "N s/m", closed(0.0, 1e3), "task damping"),
      number("lambda", &G::lambda, "1/s", closed(0.0, 1e3), "dx_r = dx_d - lambda e"),
      vector("Ld", &G::Ld, "", nonNegative(), "dynamic adaptation gain, 1 or 3n"),
      vector("Lk", &G::Lk, "", nonNegative(), "length adaptation gain, 1 or n").perSegment(),
      number("prediction_gain", &G::prediction_gain, "N/m", nonNegative(), "camera prediction term (0: none)"),
      vector("La", &G::La, "", nonNegative(), "alpha adaptation gain, 1 or n (0: fixed)").perSegment(),
      number("singularity_damping", &G::singularity_damping, "m", closed(0.0, 1.0), "mu of the damped inverse")
          .inFile("singularity_damping_mm", "mm", 1e-3),
      number("length_min_factor", &G::length_min_factor, "", positive(), "L_hat >= factor L_hat(0)"),
      number("length_max_factor", &G::length_max_factor, "", positive(), "L_hat <= factor L_hat(0)"),
      number("alpha_min_factor", &G::alpha_min_factor, "", positive(), "alpha_hat >= factor alpha_hat(0)"),
      number("alpha_max_factor", &G::alpha_max_factor, "", positive(), "alpha_hat <= factor alpha_hat(0)"),
      number("theta_max_factor", &G::theta_max_factor, "", positive(), "theta_hat <= factor theta_hat(0)"),
      number("tip_dead_zone", &G::tip_dead_zone, "m", nonNegative(), "the length law sees e shrunk by this"),
      vector("force_gain", &G::force_gain, "N/m", closed(0.0, 1e3), "tip force adaptation P^-1, 1 or 2 (0: none)").atMost(2),
      number("force_limit", &G::force_limit, "N", closed(0.0, 100.0), "bound of each force estimate component")
          .inFile("force_limit_N", "N", 1.0),
      number("force_leakage", &G::force_leakage, "1/s", nonNegative(), "sigma-modification of f_hat"),
      vector("torque_gain", &G::torque_gain, "N m/rad", closed(0.0, 10.0), "joint torque bias adaptation Gamma, 1 or n (0: none)")
          .perSegment(),
      number("torque_limit", &G::torque_limit, "N m", closed(0.0, 10.0), "bound of each torque bias component")
          .inFile("torque_limit_Nm", "N m", 1.0),
      flag("load_observer", &G::load_observer, "lengths and tip load from the camera (TipLoadObserver)"),
      inlined(&G::observer, tipLoadObserverTable()),
      number("angle_lag", &G::angle_lag, "s", closed(0.0, 1.0), "the flex chain's delay a camera sample is matched by")
          .inFile("angle_lag_ms", "ms", 1e-3),
      number("camera_residual_time", &G::camera_residual_time, "s", closed(0.0, 10.0),
             "time constant over which the camera's residual x_cam - x_model is averaged (0: none)")
          .inFile("camera_residual_time_ms", "ms", 1e-3),
      vector("valve_lag", &G::valve_lag, "s", closed(0.0, 1.0), "valve lag T_v the lead undoes, 1 or n (0: none)")
          .perSegment()
          .inFile("valve_lag_ms", "ms", 1e-3),
      number("pressure_loop_time", &G::pressure_loop_time, "s", closed(1e-6, 1.0), "time constant T_d of the lead")
          .inFile("pressure_loop_time_ms", "ms", 1e-3),
      number("velocity_cutoff_hz", &G::velocity_cutoff_hz, "Hz", closed(0.1, 1e4), "corner of the velocity filter"),
      controller_settings::pMax(&G::p_max),
      controller_settings::rateLimit(&G::rate_limit),
  };
  return t;
}

inline const settings::Table<CartesianFlGains>& cartesianFlSettings() {
  using namespace settings;
  using G = CartesianFlGains;
  static const Table<G> t{
      number("lambda", &G::lambda, "1/s", closed(0.0, 1e3), "rate of the tip error's decay"),
      number("singularity_damping", &G::singularity_damping, "m", closed(0.0, 1.0), "mu of the damped inverse")
          .inFile("singularity_damping_mm", "mm", 1e-3),
      number("velocity_cutoff_hz", &G::velocity_cutoff_hz, "Hz", closed(0.1, 1e4), "corner of the velocity filter"),
      controller_settings::pMax(&G::p_max),
      controller_settings::rateLimit(&G::rate_limit),
  };
  return t;
}

inline const settings::Table<ConstantPressureGains>& constantPressureSettings() {
  using namespace settings;
  static const Table<ConstantPressureGains> t{
      vector("p", &ConstantPressureGains::p, "bar", closed(0.0, 10.0), "the chamber pressures commanded")
          .perSegment()
          .inFile("p_bar", "bar", 1.0),
  };
  return t;
}

inline const settings::Table<ShapedLockedGains>& shapedLockedSettings() {
  using namespace settings;
  using G = ShapedLockedGains;
  static const Table<G> t{
      number("kp_L", &G::kp_L, "N/m", nonNegative(), "locked stiffness k_p^L"),
      number("kv_L", &G::kv_L, "N s/m", nonNegative(), "locked damping k_v^L"),
      number("lambda_1", &G::lambda_1, "1/s", nonNegative(), "s_L = de_L + lambda_1 e_L"),
      number("Gamma_Lk", &G::Gamma_Lk, "m/N", nonNegative(), "length adaptation"),
      number("Gamma_Ld", &G::Gamma_Ld, "", nonNegative(), "dynamic adaptation of theta_L"),
      number("P_L", &G::P_L, "m/N", positive(), "locked force estimate: F_L' = s_L / P_L"),
      number("k_E", &G::k_E, "N/m", nonNegative(), "shaped stiffness k"),
      number("kd_E", &G::kd_E, "N s/m", nonNegative(), "shaped damping k_d"),
      number("lambda_2", &G::lambda_2, "1/s", nonNegative(), "s_E = de_E + lambda_2 e_E"),
      number("Gamma_Ed", &G::Gamma_Ed, "", nonNegative(), "dynamic adaptation of theta_E"),
      number("P_E", &G::P_E, "m/N", positive(), "shaped force estimate: F_E' = Pi s_E / P_E"),
      number("gripping_stiffness", &G::gripping_stiffness, "N/m", closed(0.0, 1e4), "gripping spring K_s (0: none)")
          .inFile("gripping_stiffness_N_per_m", "N/m", 1.0),
      flag("use_camera_tips", &G::use_camera_tips, "read the camera's tips (else the lengths are not adapted)"),
      number("prediction_gain", &G::prediction_gain, "N/m", nonNegative(), "camera prediction term of the length law"),
      number("force_limit", &G::force_limit, "N", nonNegative(), "bound of each force estimate (anti-windup)")
          .inFile("force_limit_N", "N", 1.0),
      number("length_min_factor", &G::length_min_factor, "", positive(), "L_hat >= factor L_hat(0)"),
      number("length_max_factor", &G::length_max_factor, "", positive(), "L_hat <= factor L_hat(0)"),
      number("theta_min_factor", &G::theta_min_factor, "", positive(), "theta_hat >= factor theta(0)"),
      number("theta_max_factor", &G::theta_max_factor, "", positive(), "theta_hat <= factor theta(0)"),
      number("singularity_damping", &G::singularity_damping, "m", nonNegative(), "mu of the damped inverse J^+")
          .inFile("singularity_damping_mm", "mm", 1e-3),
      number("singularity_band", &G::singularity_band, "m", nonNegative(), "damping only below this singular value")
          .inFile("singularity_band_mm", "mm", 1e-3),
      number("velocity_cutoff_hz", &G::velocity_cutoff_hz, "Hz", positive(), "corner of the angle-rate filter"),
      controller_settings::pMax(&G::p_max),
      controller_settings::rateLimit(&G::rate_limit),
      number("valve_lag", &G::valve_lag, "s", closed(0.0, 1.0), "valve lag T_v of the chambers (0: none)")
          .inFile("valve_lag_ms", "ms", 1e-3),
      number("valve_lag_segment2", &G::valve_lag_segment2, "s", closed(-1.0, 1.0),
             "segment 2's valve lag when it differs (< 0: valve_lag)")
          .inFile("valve_lag_segment2_ms", "ms", 1e-3),
      flag("gripping_feedforward", &G::gripping_feedforward, "the spring's force at the reference, fed forward"),
      number("pressure_loop_time", &G::pressure_loop_time, "s", closed(1e-6, 1.0), "T_d of the pressure loop")
          .inFile("pressure_loop_time_ms", "ms", 1e-3),
      flag("pressure_lead", &G::pressure_lead, "a lead on the wanted pressure instead of the measured boost"),
      number("sensor_lag", &G::sensor_lag, "s", closed(0.0, 1.0), "angle sensor lag T_s undone (0: none)")
          .inFile("sensor_lag_ms", "ms", 1e-3),
      flag("regulate_squeeze", &G::regulate_squeeze, "the grip-force law sets the squeeze"),
      number("friction_min", &G::friction_min, "", closed(1e-3, 10.0), "lower bound of the pads' friction (told)"),
      number("object_mass", &G::object_mass, "kg", closed(0.0, 10.0), "told mass: the prior need (0: none)")
          .inFile("object_mass_kg", "kg", 1.0),
      number("grip_margin", &G::grip_margin, "", closed(1.0, 100.0), "safety factor on the need"),
      number("grip_aim", &G::grip_aim, "", closed(1.0, 1.5), "target = grip_aim x grip_margin x need"),
      number("grip_force_min", &G::grip_force_min, "N", closed(0.0, 100.0), "squeeze floor")
          .inFile("grip_force_min_N", "N", 1.0),
      number("grip_force_max", &G::grip_force_max, "N", closed(0.0, 100.0), "the largest squeeze the law asks for")
          .inFile("grip_force_max_N", "N", 1.0),
      number("load_filter_time", &G::load_filter_time, "s", closed(1e-6, 10.0), "the felt load's low-pass")
          .inFile("load_filter_time_ms", "ms", 1e-3),
      number("prior_fade_time", &G::prior_fade_time, "s", closed(1e-6, 1e3), "the told mass's prior fades with this")
          .inFile("prior_fade_time_ms", "ms", 1e-3),
      number("disturbance_max", &G::disturbance_max, "N", closed(0.0, 100.0), "told bound of a sudden tip force")
          .inFile("disturbance_max_N", "N", 1.0),
      nested("sequence", &G::sequence, graspSequenceSettings(),
             "the grasp made by the controller: close on contact, load, hold, place, release (docs/control.md)"),
      nested("slip", &G::slip, slipDetectorSettings(),
             "slip read from the felt friction use: the squeeze raised when the load outruns it (docs/control.md)"),
  };
  return t;
}

}  // namespace softgrip
