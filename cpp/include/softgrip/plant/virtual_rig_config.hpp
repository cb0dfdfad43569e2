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
#include "softgrip/core/types.hpp"

namespace softgrip {

/// Thrown for a configuration value that makes no physical sense; the message names the key.
class InvalidRigConfig : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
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
  /// @throw InvalidRigConfig naming the offending key.
  void validate() const;
};

}  // namespace softgrip
