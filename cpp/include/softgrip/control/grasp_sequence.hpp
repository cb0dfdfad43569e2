// A grasp as a sequence (docs/control.md, "Made, held, placed"): the gripper closes on an
// object that rests on a support, loads it to the squeeze its need asks for, holds it while it
// moves, puts it back and lets go. Each phase ends on what the fingers feel, not on a clock,
// except where the user says how long (the hold, the place and the release):
//   Close   tips start open (start_width); the width follows a reference closing at close_speed
//           until contact is felt: the squeeze the measured pressures make (low-passed over
//           contact_time) rises contact_force above its slow average while closing (10 x
//           contact_time), while the width has stopped closing
//           (its rate, low-passed twice over contact_time, slower than half close_speed; the
//           rate is the measured width's change, or the tips' rates by the angles with
//           still_from_angles) a quarter of stall_gap behind its reference, or the width
//           stands stall_gap behind it;
//   Load    the squeeze target ramps from the contact to the grip law's over load_time; the
//           phase ends when the felt squeeze reaches loaded_share of the target with the
//           width standing still (the pads on the object, not a squeeze closing on nothing):
//           only then may the support go (supportWanted());
//   Hold    the grip law holds the object while the reference moves it, for hold_time;
//   Place   the object is taken back to where the grasp was made over place_time;
//   Release the squeeze ramps to zero over release_time, the support back under the object;
//   Open    the width follows a reference opening at open_speed to the made width + 2 open_gap;
//   Done    the tips stay open.
// The sequence decides; the controller acts (shaped_locked_controller.cpp) and the reference
// follows the sequence's clock (SequencedGraspReference). No allocation.
#pragma once

#include <cmath>
#include <limits>

#include "softgrip/core/settings.hpp"

namespace softgrip {

enum class GraspPhase { Close = 0, Load, Hold, Place, Release, Open, Done };

const char* toString(GraspPhase p);

struct GraspSequenceSettings {
  bool enabled = false;
  /// [m] the tips' distance at the start: open on objects up to start_width - 10 mm wide with
  /// 5 mm or more on each side (34 mm: sides up to 24 mm).
  double start_width = 0.034;
  double close_speed = 0.01;   ///< [m/s] the closing reference's speed
  double contact_force = 0.04; ///< [N] felt squeeze per pad that says both pads touch
  double contact_time = 0.02;  ///< [s] the felt squeeze's low-pass time constant
  double stall_gap = 0.002;    ///< [m] the width this far behind its closing reference: a stall
  double min_width = 0.002;    ///< [m] closed this far with nothing felt: no object (Open)
  double load_time = 0.3;      ///< [s] the squeeze target's ramp from contact to the grip law's
  double loaded_share = 0.9;   ///< the felt squeeze at this share of the target ends the load
  double hold_time = std::numeric_limits<double>::infinity();  ///< [s] before placing
  double place_time = 1.0;     ///< [s] back to where the grasp was made
  double release_time = 0.5;   ///< [s] the squeeze's ramp down to zero
  double open_speed = 0.01;    ///< [m/s] the opening reference's speed
  double open_gap = 0.005;     ///< [m] per pad: how far beyond the made width the tips open
  /// [s] time constant of the free-motion baseline: the tip force each finger's pressures make
  /// by the told model while it touches nothing is the model's error, fed forward and taken
  /// off what the pads feel (shaped_locked_controller.cpp); taken at the start, followed while
  /// the width is positioned, frozen in contact. inf: the start's value only.
  double baseline_time = 0.5;
  /// The baseline follows the pose once the pads touch: each segment's stiffness error
  /// K - K_0, fitted in free motion (stiffness_error_fit.hpp), adds the change
  /// J^+T (K - K_0) (q - q_touch) of the model's error to the baseline frozen at the touch.
  /// false: the baseline stays as it was at the touch.
  bool pose_baseline = true;
  /// Whether the width stands still (the contact's cues) is read from the tips' rates by the
  /// measured angles (J dq along the grasp axis), low-passed as the width's change is. false:
  /// from the change of the measured width, which through a camera jumps by the frame's noise
  /// at each frame, and on the virtual rig declared the contact up to 0.86 s late (docs/control.md).
  bool still_from_angles = true;
  /// @throw std::invalid_argument naming the first bad field.
  void validate() const;
};

class GraspSequence {
 public:
  explicit GraspSequence(const GraspSequenceSettings& s = GraspSequenceSettings());

  /// At the controller's start: time t [s], the measured width [m] (the distance of the tips).
  void reset(double t, double width);
  /// One period at time t: the measured width [m], the squeeze per pad the measured pressures
  /// make by the told model [N], and the grip law's target [N]; width_rate [m/s], the width's
  /// rate measured apart from the width (NaN: none, the width's change is read instead).
  void update(double t, double dt, double width, double felt_squeeze, double target,
              double width_rate = std::numeric_limits<double>::quiet_NaN());

  GraspPhase phase() const { return phase_; }
  double phaseStart() const { return phase_t0_; }
  /// Time the hold began [s] (+inf before) and the placing began [s] (+inf before).
  double holdStart() const { return hold_t0_; }
  double placeStart() const { return place_t0_; }
  /// true while the width is a position reference (Close, Open, Done); then widthReference()
  /// and widthRate() say where; otherwise the squeeze is regulated, scaled by squeezeScale().
  bool positionsWidth() const;
  double widthReference() const { return width_ref_; }
  double widthRate() const { return width_rate_; }
  /// Share of the grip law's target the squeeze is pinned to (0 to 1).
  double squeezeScale() const { return scale_; }
  /// The squeeze floor while loading: the contact's (so the ramp starts where the pads are).
  double contactSqueeze() const { return contact_squeeze_; }
  /// Whether the object should be on its support now (before the load is made, after placing).
  bool supportWanted() const { return supportWanted(phase_); }
  static bool supportWanted(GraspPhase p) { return p < GraspPhase::Hold || p >= GraspPhase::Release; }
  double feltSqueeze() const { return felt_; }
  /// While closing: something pushes the tips (the felt squeeze risen contact_force with the
  /// width a quarter stall_gap behind its reference, or a stall_gap behind), whether or not
  /// the width stands still, and for as long again as it did once it stops. The free-motion
  /// fit of the model's error takes no samples then (the pads' pressing is not its error).
  /// false in every other phase.
  bool pressing() const { return phase_ == GraspPhase::Close && press_time_ > 0.0; }
  const GraspSequenceSettings& settings() const { return s_; }

 private:
  void enter(GraspPhase p, double t);
  void close(double t, double dt, double width);
  void open(double dt);
  bool still() const { return std::abs(rate_) < 0.5 * s_.close_speed; }

  GraspSequenceSettings s_;
  GraspPhase phase_ = GraspPhase::Close;
  double phase_t0_ = 0.0, hold_t0_ = 0.0, place_t0_ = 0.0;
  double width_ref_ = 0.0, width_rate_ = 0.0, made_width_ = 0.0, start_ref_ = 0.0;
  double cue_time_ = 0.0;    // [s] a contact cue has held
  double press_time_ = 0.0;  // [s] the tips have been pushed (pressing())
  double dt_ = -1.0, fast_ = 0.0, slow_ = 0.0;  // the two low-passes' factors at dt_
  double felt_ = 0.0, scale_ = 0.0, contact_squeeze_ = 0.0;
  double width_f_ = 0.0, rate_ = 0.0;  // the measured width low-passed, and its rate
  double rate_f_ = 0.0;                // a width rate given to update(), low-passed once
  double free_felt_ = 0.0;             // the felt squeeze's slow average while closing
};

/// The sequence's settings (core/settings.hpp): the gains' "sequence" table.
inline const settings::Table<GraspSequenceSettings>& graspSequenceSettings() {
  using C = GraspSequenceSettings;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "make the grasp: close on contact, load, hold, place, release (needs regulate_squeeze)"),
      number("start_width", &C::start_width, "m", positive(), "the tips' distance at the start (34 mm: objects up to 24 mm, 5 mm a side)"),
      number("close_speed", &C::close_speed, "m/s", positive(), "the closing width reference's speed"),
      number("contact_force", &C::contact_force, "N", positive(), "felt squeeze per pad that says the pads touch"),
      number("contact_time", &C::contact_time, "s", positive(), "the felt squeeze's low-pass time constant"),
      number("stall_gap", &C::stall_gap, "m", positive(), "the width this far behind its closing reference: a stall (contact)"),
      number("min_width", &C::min_width, "m", nonNegative(), "closed this far with nothing felt: no object, open again"),
      number("load_time", &C::load_time, "s", positive(), "the squeeze's ramp from contact to the grip law's target"),
      number("loaded_share", &C::loaded_share, "", closed(0.0, 1.0), "the felt squeeze at this share of the target ends the load"),
      number("hold_time", &C::hold_time, "s", nonNegative(), "how long to hold before placing; none: to the end").noneAt(kInf),
      number("place_time", &C::place_time, "s", positive(), "back to where the grasp was made"),
      number("release_time", &C::release_time, "s", positive(), "the squeeze's ramp down to zero"),
      number("open_speed", &C::open_speed, "m/s", positive(), "the opening width reference's speed"),
      number("open_gap", &C::open_gap, "m", nonNegative(), "per pad: how far beyond the made width the tips open"),
      number("baseline_time", &C::baseline_time, "s", positive(),
             "the free-motion baseline's time constant (the told model's error, fed forward and taken off the felt forces; inf: the start's only)")
          .orInfinity(),
      flag("pose_baseline", &C::pose_baseline,
           "in contact, the baseline follows the pose by the stiffness error fitted in free motion (false: frozen at the touch)"),
      flag("still_from_angles", &C::still_from_angles,
           "the width's standing still (contact) read from the tips' rates by the angles, not from the measured width's change"),
  };
  return t;
}

}  // namespace softgrip
