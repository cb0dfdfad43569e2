// VirtualRigConfig: every number the virtual rig assumes about the hardware
// (docs/virtual_rig.md), each a documented default that a config can change. Units: SI, pressure in bar.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/model/simulate.hpp"  // Method
#include "softgrip/core/settings.hpp"
#include "softgrip/core/types.hpp"

namespace softgrip {

/// Thrown for a configuration value that makes no physical sense; the message names the key.
class InvalidRigConfig : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
  /// key: the dotted key at fault ("camera.rate", "force.times[2]"), so that a reader can
  /// point at where the user wrote it (the TOML reader's file:line:col).
  InvalidRigConfig(std::string key, const std::string& what)
      : std::invalid_argument(what), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// Highest flex filter order (first-order sections in cascade) the virtual rig models.
constexpr int kMaxFlexOrder = 4;
/// Longest flex transport/ADC delay the virtual rig models [s] (its delay line is sized by it).
constexpr double kMaxFlexDelay = 0.1;
/// Longest camera latency the virtual rig models [s].
constexpr double kMaxCameraLatency = 1.0;

/// A compliant ("resilient") obstacle: the half-plane behind a line through `point` with
/// outward unit normal `normal` (pointing into free space). Penalty contact on the fingertip:
/// with penetration d = -normal.(tip - point) > 0 the tip feels
///   f = normal * max(0, stiffness d - damping normal.v_tip)       (pushes only, no friction).
struct ObstacleConfig {
  bool enabled = false;
  Vec2 point = Vec2(0.06, 0.0);    ///< a point on the surface [m] (default: wall at x = 60 mm)
  Vec2 normal = Vec2(-1.0, 0.0);   ///< outward normal (normalised on validation)
  double stiffness = 200.0;        ///< [N/m]: a soft foam block, ~2 mm under 0.4 N
  double damping = 0.5;            ///< [N s/m]
};

/// A load cell that intercepts the tip (thesis section 6.1): its face is a half-plane like the
/// obstacle's (stiff penalty contact, no friction), and it reads the normal contact force
/// with white noise. Position it with `point` and `normal` (default: a face at x = 90 mm
/// facing -x, which a tip bending towards +x meets).
struct LoadCellConfig {
  bool enabled = false;
  Vec2 point = Vec2(0.09, 0.0);    ///< a point on the face [m]
  Vec2 normal = Vec2(-1.0, 0.0);   ///< outward normal of the face (normalised on validation)
  double stiffness = 2000.0;       ///< [N/m]: a load cell with a rubber pad, 0.1 mm per 0.2 N
  double damping = 2.0;            ///< [N s/m]
  double noise = 0.002;            ///< [N] std of white noise on the reading
};

/// A camera and tracker that see the fingertip (thesis chapter 6: image processing): frames
/// at `rate`, each a capture of the true (deflected) tip plus white noise per axis, available
/// to the controller `latency` after its capture. A frame is lost (an invalid sample, never a
/// stale position) with probability drop_probability, and every frame captured in
/// [dropout_start, dropout_end) is lost (a camera dropout). Frames are captured at the first
/// plant sample at or after each frame time j / rate; the camera's noise has its own seeded
/// generator, so turning the camera on does not change the flex or pressure noise.
struct CameraConfig {
  bool enabled = false;
  double rate = 60.0;              ///< [Hz] frame rate, <= the sample rate
  double latency = 0.025;          ///< [s] capture -> available, 0..kMaxCameraLatency
  double noise = 0.0002;           ///< [m] std per axis (0.2 mm)
  double drop_probability = 0.0;   ///< [0, 1): chance that a frame is lost
  double dropout_start = 1e300;    ///< [s] frames captured in [start, end) are lost
  double dropout_end = 1e300;      ///< [s]
};

/// External tip force in the finger base frame [N]. Either constant over [start, end) or,
/// when `times` is non-empty, sampled: linear interpolation of `forces` (rows) over `times`
/// [s], zero outside [times.front(), times.back()].
struct ForceProfileConfig {
  bool enabled = false;
  double start = 1.0;              ///< [s]
  double end = 1e300;              ///< [s] (default: until the end of the run)
  Vec2 force = Vec2(0.2, 0.0);     ///< [N] (thesis chapter 6 applies 0.2 N)
  std::vector<double> times;       ///< sampled profile: strictly increasing [s]
  std::vector<Vec2, Eigen::aligned_allocator<Vec2>> forces;  ///< one per time [N]
};

struct VirtualRigConfig {
  double sample_rate = 1000.0;     ///< [Hz] sensor sampling and command update (thesis: 1 kHz)

  // --- pneumatics: commanded -> chamber pressure, per chamber ----------------------------
  /// First-order time constants [s], one per chamber; chamber i >= size uses the last entry.
  /// Segment 2 has the larger hollow volume and fills more slowly (thesis section 4.2.1).
  std::vector<double> time_constant = {0.03, 0.05};
  double rate_limit = 20.0;        ///< [bar/s] slew limit of the proportional valves
  double p_max = 2.0;              ///< [bar] chamber pressure saturates to [0, p_max]

  // --- sensors ----------------------------------------------------------------------------
  double flex_noise = 0.003;       ///< [rad] std of white noise on the flex angle (before the filter)
  double flex_quantum = 0.0015;    ///< [rad] ADC step (~ 10 bit over 1.5 rad); 0 = none
  double flex_cutoff = 30.0;       ///< [Hz] corner of each low-pass section; 0 = no filter
  /// Number of identical first-order sections at flex_cutoff in cascade (1..kMaxFlexOrder):
  /// 1 is the thesis amplifier's RC filter; more model an anti-aliasing stage or a second
  /// amplifier. Each section adds about 1/(2 pi flex_cutoff) of delay at low frequencies.
  int flex_order = 1;
  /// Pure delay of the flex reading [s] (ADC timing, transport), 0..kMaxFlexDelay: the
  /// sensor sees the angle of flex_delay seconds ago (linear interpolation between samples).
  double flex_delay = 0.0;
  double pressure_noise = 0.005;   ///< [bar] std of white noise on the pressure reading

  // --- sensor errors a calibration has to find (docs/calibration.md) ----------------------
  // One entry per segment, the last entry repeating. The flex sensor reads
  //   offset_i + drift_i t + scale_i * play_i(q(t - flex_delay))
  // before its noise, filter and ADC: play_i is a backlash of total width hysteresis_i (its
  // output moves only when the angle is more than hysteresis_i / 2 away from it; settled on
  // the rest angle at reset), t the time since reset. The defaults are an ideal sensor.
  std::vector<double> flex_offset = {0.0};      ///< [rad]
  std::vector<double> flex_scale = {1.0};       ///< [1] reading per true rad
  std::vector<double> flex_hysteresis = {0.0};  ///< [rad] width of the backlash
  std::vector<double> flex_drift = {0.0};       ///< [rad/s] offset drift
  std::vector<double> pressure_offset = {0.0};  ///< [bar] reading of a vented chamber

  // --- unmodelled effects -----------------------------------------------------------------
  ObstacleConfig obstacle;
  ForceProfileConfig force;
  LoadCellConfig load_cell;
  CameraConfig camera;
  /// Rotational compliance under tip load (chapter 6, the deflection beta of the thesis's
  /// Fig 5-1), quasi-static: the whole finger turns about its base by
  /// beta_0 = base_compliance * (moment of the tip force about the base), and segment 2 turns
  /// about the junction by beta_1 = junction_compliance * (moment about the junction), both
  /// [rad/(N m)], 0 = off (default). The flex sensors do not see beta (docs/virtual_rig.md).
  double base_compliance = 0.0;
  double junction_compliance = 0.0;

  std::uint64_t seed = 1;          ///< noise seed: the same seed gives the same log
  /// Plant integrator. ROS2 (default): the model layer's L-stable W-method, with the wall's
  /// stiffness in its W matrix during contact; against a 40-sub-step RK4 it is within
  /// ~1e-4 rad in free motion and ~6e-4 rad through contact events at 2 steps per ms, below
  /// the filtered flex noise, at a tenth of RK4's cost, and it stays practical for fingers of
  /// many segments, whose RK4 needs hundreds of sub-steps. RK4: the 4th-order reference.
  Method integrator = Method::Ros2;
  int substeps = 0;                ///< sub-steps per sample; 0 = automatic (RK4: rk4Substeps
                                   ///< with the contact; ROS2: steps of at most kRos2MaxStepContact,
                                   ///< model/ros2.hpp)

  double period() const { return 1.0 / sample_rate; }
  /// Time constant of chamber i (0-based).
  double timeConstant(int i) const {
    return time_constant.empty() ? 0.0
                                 : time_constant[std::min<size_t>(i, time_constant.size() - 1)];
  }
  /// Entry i (0-based) of a per-segment vector, the last entry repeating (empty: `fallback`).
  static double segmentValue(const std::vector<double>& v, int i, double fallback) {
    return v.empty() ? fallback : v[std::min<size_t>(i, v.size() - 1)];
  }
  /// True when a flex or pressure sensor error differs from the ideal sensor's.
  bool hasSensorErrors() const;
  /// @throw InvalidRigConfig naming the offending key.
  void validate() const;
};

// ---- the settings table: every key of the virtual rig, declared once -----------------------
// The TOML reader (softgrip-virtual-rig's [virtual_rig]), the Python dict reader/writer
// (VirtualRig(config=...)), the sweep's rig keys and docs/virtual_rig.md's key table all
// come from these declarations; a new setting is a member above and one line here
// (docs/architecture.md, "A new setting"). Bounds are checked by every reader and by
// validate(); cross-field rules (camera.rate <= sample_rate, ...) stay in validate().

inline const settings::Table<ObstacleConfig>& obstacleSettings() {
  using C = ObstacleConfig;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "the compliant wall; giving an obstacle table enables it"),
      vec2("point", &C::point, "m", anyFinite(), "a point on its surface (default: a wall at x = 60 mm)"),
      vec2("normal", &C::normal, "", anyFinite(), "outward normal, into free space (normalised; facing the finger)"),
      number("stiffness", &C::stiffness, "N/m", nonNegative(), "penalty stiffness: a soft foam block, ~2 mm under 0.4 N"),
      number("damping", &C::damping, "N s/m", nonNegative(), "penalty damping (pushes only)"),
  };
  return t;
}

inline const settings::Table<LoadCellConfig>& loadCellSettings() {
  using C = LoadCellConfig;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "the load cell face of thesis section 6.1; giving a load_cell table enables it"),
      vec2("point", &C::point, "m", anyFinite(), "a point on its face (default: x = 90 mm)"),
      vec2("normal", &C::normal, "", anyFinite(), "outward normal of the face (normalised)"),
      number("stiffness", &C::stiffness, "N/m", positive(), "a load cell with a rubber pad: 0.1 mm per 0.2 N"),
      number("damping", &C::damping, "N s/m", nonNegative(), "contact damping"),
      number("noise", &C::noise, "N", nonNegative(), "std of white noise on its reading"),
  };
  return t;
}

inline const settings::Table<CameraConfig>& cameraSettings() {
  using C = CameraConfig;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "the tip camera and tracker of thesis chapter 6"),
      number("rate", &C::rate, "Hz", positive(), "frame rate (<= sample_rate)"),
      number("latency", &C::latency, "s", closed(0.0, kMaxCameraLatency), "capture to available"),
      number("noise", &C::noise, "m", nonNegative(), "std per axis (0.2 mm)"),
      number("drop_probability", &C::drop_probability, "", halfOpen(0.0, 1.0),
             "chance that a frame is lost (the marker not found)"),
      number("dropout_start", &C::dropout_start, "s", anyFinite(),
             "every frame captured in [dropout_start, dropout_end) is lost; none: no dropout").noneAt(1e300),
      number("dropout_end", &C::dropout_end, "s", anyFinite(), "end of the camera dropout").noneAt(1e300),
  };
  return t;
}

inline const settings::Table<ForceProfileConfig>& forceSettings() {
  using C = ForceProfileConfig;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "an external tip force; giving a force table enables it"),
      number("start", &C::start, "s", anyFinite(), "constant force from start ..."),
      number("end", &C::end, "s", anyFinite(), "... until end (none: to the end of the run)").noneAt(1e300),
      vec2("force", &C::force, "N", anyFinite(), "the constant force, finger base frame (chapter 6 applies 0.2 N)"),
      vector("times", &C::times, "s", anyFinite(), "sampled profile instead of the window: strictly increasing times"),
      vec2List("forces", &C::forces, "N", anyFinite(), "one force per time, linearly interpolated, zero outside"),
  };
  return t;
}

inline const settings::Table<VirtualRigConfig>& virtualRigSettings() {
  using C = VirtualRigConfig;
  using namespace settings;
  static const Table<C> t{
      number("sample_rate", &C::sample_rate, "Hz", positive(), "sensor sampling and command update: the thesis loop rate"),
      vector("time_constant", &C::time_constant, "s", nonNegative(),
             "valve + chamber first-order lag per chamber (last entry repeats); segment 2's larger volume fills slower (thesis 4.2.1)")
          .perSegment(),
      number("rate_limit", &C::rate_limit, "bar/s", positive(), "valve slew limit; above what the thesis sines need (1.2 bar/s)"),
      number("p_max", &C::p_max, "bar", positive(), "chamber pressure saturates to [0, p_max]; above the thesis ramp's 1.8 bar"),
      number("flex_noise", &C::flex_noise, "rad", nonNegative(), "std of white noise on the flex angle, before the filter"),
      number("flex_quantum", &C::flex_quantum, "rad", nonNegative(), "ADC step, a 10-bit ADC over ~1.5 rad (0: none)"),
      number("flex_cutoff", &C::flex_cutoff, "Hz", nonNegative(), "corner of each flex low-pass section, the thesis's 30 Hz (0: no filter)"),
      integer("flex_order", &C::flex_order, closed(1, kMaxFlexOrder),
              "first-order flex low-pass sections in cascade (1: the thesis amplifier's RC filter)"),
      number("flex_delay", &C::flex_delay, "s", closed(0.0, kMaxFlexDelay), "pure delay of the flex reading (ADC timing, transport)"),
      number("pressure_noise", &C::pressure_noise, "bar", nonNegative(), "std of white noise on the pressure reading (Festo SDE1 class)"),
      vector("flex_offset", &C::flex_offset, "rad", anyFinite(),
             "flex reading of a straight segment at t = 0, per segment (last entry repeats; a calibration finds it)")
          .perSegment(),
      vector("flex_scale", &C::flex_scale, "", positive(), "flex reading per true rad, per segment (last entry repeats)")
          .perSegment(),
      vector("flex_hysteresis", &C::flex_hysteresis, "rad", nonNegative(),
             "width of the flex sensor's backlash (play) per segment: the reading moves only when the angle is more than half of it away")
          .perSegment(),
      vector("flex_drift", &C::flex_drift, "rad/s", anyFinite(), "drift of the flex offset per segment, from reset on")
          .perSegment(),
      vector("pressure_offset", &C::pressure_offset, "bar", anyFinite(),
             "pressure reading of a vented chamber, per segment (last entry repeats)")
          .perSegment(),
      nested("obstacle", &C::obstacle, obstacleSettings(), "a compliant wall the tip can press into",
             {/*enabled_when_given=*/true, /*checked_only_when_enabled=*/true}),
      nested("force", &C::force, forceSettings(), "an external force on the tip", {true, true}),
      number("base_compliance", &C::base_compliance, "rad/(N m)", nonNegative(),
             "base deflection beta_0 per moment of the tip force (0: off)"),
      number("junction_compliance", &C::junction_compliance, "rad/(N m)", nonNegative(),
             "junction deflection beta_1 per moment about the junction (needs n >= 2; 0: off)"),
      nested("load_cell", &C::load_cell, loadCellSettings(), "a load cell face that reads the contact force",
             {true, true}),
      nested("camera", &C::camera, cameraSettings(), "a camera and tracker that see the tip", {false, true}),
      seed("seed", &C::seed, "noise seed: the same seed gives the same log"),
      choice("integrator", &C::integrator, {{"rk4", Method::Rk4}, {"ros2", Method::Ros2}},
             "plant integrator: ros2, the L-stable W-method (fast, practical for many segments), or rk4, the 4th-order reference"),
      integer("substeps", &C::substeps, nonNegative(),
              "integrator sub-steps per sample; 0: automatic (ROS2: steps <= 0.5 ms; RK4 from stiffness and contact)"),
  };
  return t;
}

}  // namespace softgrip
