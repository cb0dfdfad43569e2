#include "softgrip/control/grasp_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace softgrip {

const char* toString(GraspPhase p) {
  switch (p) {
    case GraspPhase::Close: return "close";
    case GraspPhase::Load: return "load";
    case GraspPhase::Hold: return "hold";
    case GraspPhase::Place: return "place";
    case GraspPhase::Release: return "release";
    case GraspPhase::Open: return "open";
    case GraspPhase::Done: return "done";
  }
  return "unknown";
}

void GraspSequenceSettings::validate() const {
  if (const auto v = settings::firstViolation(graspSequenceSettings(), *this))
    throw std::invalid_argument("grasp sequence: " + v->first + " = " + v->second);
  if (!(min_width < start_width))
    throw std::invalid_argument("grasp sequence: min_width = " + std::to_string(min_width) +
                                " m must be below start_width = " + std::to_string(start_width) + " m");
}

GraspSequence::GraspSequence(const GraspSequenceSettings& s) : s_(s) { s_.validate(); }

void GraspSequence::reset(double t, double width) {
  felt_ = scale_ = contact_squeeze_ = rate_ = rate_f_ = 0.0;
  free_felt_ = 0.0;
  made_width_ = width_ref_ = width_f_ = start_ref_ = width;
  cue_time_ = press_time_ = 0.0;
  width_rate_ = -s_.close_speed;
  hold_t0_ = place_t0_ = std::numeric_limits<double>::infinity();
  enter(GraspPhase::Close, t);
}

bool GraspSequence::positionsWidth() const {
  return phase_ == GraspPhase::Close || phase_ == GraspPhase::Open || phase_ == GraspPhase::Done;
}

void GraspSequence::enter(GraspPhase p, double t) {
  phase_ = p;
  phase_t0_ = t;
  if (p == GraspPhase::Hold) hold_t0_ = t;
  if (p == GraspPhase::Place) place_t0_ = t;
}

void GraspSequence::update(double t, double dt, double width, double felt_squeeze, double target,
                           double width_rate) {
  if (dt != dt_) {  // (the period is constant: the exponentials once)
    dt_ = dt;
    fast_ = 1.0 - std::exp(-dt / s_.contact_time);
    slow_ = 1.0 - std::exp(-dt / (10.0 * s_.contact_time));
  }
  const double a = fast_;
  felt_ += a * (felt_squeeze - felt_);
  if (phase_ == GraspPhase::Close) free_felt_ += slow_ * (felt_ - free_felt_);
  const double dw = a * (width - width_f_);
  width_f_ += dw;
  // a rate given is low-passed twice, as the width's change is (once with the width, once here)
  if (std::isnan(width_rate)) {
    rate_ += a * (dw / dt - rate_);
  } else {
    rate_f_ += a * (width_rate - rate_f_);
    rate_ += a * (rate_f_ - rate_);
  }
  const double in_phase = t - phase_t0_;
  switch (phase_) {
    case GraspPhase::Close: close(t, dt, width); break;
    case GraspPhase::Load:
      scale_ = std::min(1.0, in_phase / s_.load_time);
      if (scale_ >= 1.0 && felt_ >= s_.loaded_share * target && still()) enter(GraspPhase::Hold, t);
      break;
    case GraspPhase::Hold:
      if (in_phase >= s_.hold_time) enter(GraspPhase::Place, t);
      break;
    case GraspPhase::Place:
      if (in_phase >= s_.place_time) enter(GraspPhase::Release, t);
      break;
    case GraspPhase::Release:
      scale_ = std::max(0.0, 1.0 - in_phase / s_.release_time);
      if (scale_ <= 0.0) {
        width_ref_ = width;
        width_rate_ = s_.open_speed;
        enter(GraspPhase::Open, t);
      }
      break;
    case GraspPhase::Open: open(dt); if (width_rate_ == 0.0) enter(GraspPhase::Done, t); break;
    case GraspPhase::Done: break;
  }
}

// Contact is the felt squeeze or the width stalling behind its reference; closed to
// min_width with neither, there is nothing to grasp and the tips open again.
void GraspSequence::close(double t, double dt, double width) {
  width_ref_ = std::max(s_.min_width, width_ref_ - s_.close_speed * dt);
  // The felt squeeze counts once the width lags its reference a quarter of the stall gap
  // (the pads held back by something), not at the start, where the pressures settle.
  // The squeeze is felt as a rise over its slow average while closing free (ten times the
  // contact filter): a told model that is off feels a squeeze where there is none, and that
  // offset is not contact. A stall is a width that stands behind its reference, not one
  // that runs away from it.
  // Neither counts before the reference has closed a stall gap: the tips start clear of the
  // faces, and in the first periods the width has not yet begun to follow (it lags, standing
  // still) while the commands settle.
  const double lag = width - width_ref_;
  const bool under_way = start_ref_ - width_ref_ >= s_.stall_gap;
  const bool felt_cue = under_way && felt_ - free_felt_ >= s_.contact_force && lag >= 0.25 * s_.stall_gap;
  const bool stall_cue = under_way && lag >= s_.stall_gap;
  // Something pushes the tips (pressing()): either cue, whether or not the width stands still.
  // Read from a width that is noisy (the virtual rig's camera), still() comes and goes and
  // the contact can be declared long after the pads press; what the pads feel and the lag
  // say it at once. It counts down as the cue does, so a blip pauses the fit only as long.
  const bool pushed = felt_cue || stall_cue;
  press_time_ = pushed ? press_time_ + dt : std::max(0.0, press_time_ - dt);
  // A cue must have held for twice the contact filter's time more than it has not: the pads
  // stay on the object, while a command's chatter makes blips of either cue that come and go
  // (and flickers a true one).
  cue_time_ = pushed && still() ? cue_time_ + dt : std::max(0.0, cue_time_ - dt);
  if (cue_time_ >= 2.0 * s_.contact_time - 1e-12) {
    made_width_ = width;
    contact_squeeze_ = std::max(0.0, felt_ - free_felt_);
    width_rate_ = 0.0;
    scale_ = 0.0;
    enter(GraspPhase::Load, t);
  } else if (width_ref_ <= s_.min_width) {
    made_width_ = width - 2.0 * s_.open_gap;  // open back to where the tips were
    width_rate_ = s_.open_speed;
    enter(GraspPhase::Open, t);
  }
}

void GraspSequence::open(double dt) {
  const double goal = made_width_ + 2.0 * s_.open_gap;
  width_ref_ = std::min(goal, width_ref_ + s_.open_speed * dt);
  if (width_ref_ >= goal) width_rate_ = 0.0;
}

}  // namespace softgrip
