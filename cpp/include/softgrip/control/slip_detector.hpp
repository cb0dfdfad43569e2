// Slip read from what the fingers feel (docs/control.md, "Slip"): the pads' friction in use.
//
// The pads stick while the load they carry across the grasp axis, L, stays within what their
// friction allows, |L| <= 2 mu N (N the squeeze per pad). The grip-force law sets
// N = aim x margin x |L| / (2 mu_min), so in a hold the felt friction use
//     u = |L| / (2 N mu_min)
// sits at 1 / (aim x margin) (0.56 at the defaults). u climbs only when the load outruns the
// squeeze: a load put on the object faster than the valves follow, an object heavier than the
// squeeze was made for (at the lift), a path accelerating harder than the law expected. The pads
// of friction mu >= mu_min slip at u = mu / mu_min >= 1; the detector trips earlier, once
// u >= trip_share (< 1) has held for dwell_time, and raises the squeeze target at once to
//     boost x aim x margin x |L| / (2 mu_min)    (at most force_max),
// following |L| while it trips, held for hold_time after the last trip, then relaxed back to
// the law's target over relax_time. L and N are the felt ones (the measured pressures and
// angles through the told model, grip_force.hpp), low-passed over filter_time against the
// sensor noise. No object, no tactile sensor, no camera: it needs no more than the law.
//
// What it cannot see: pads whose friction is below trip_share x mu_min slide at u = mu / mu_min
// before it trips, and a sliding pad carries a constant mu N, which the fingers do not tell
// from a held object (docs/control.md says how often that is a miss). No allocation.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "softgrip/control/grip_force.hpp"
#include "softgrip/core/settings.hpp"

namespace softgrip {

struct SlipDetectorSettings {
  bool enabled = false;
  double trip_share = 0.8;     ///< trips at a felt friction use |L| / (2 N mu_min) of this (< 1)
  double filter_time = 0.01;   ///< [s] low-pass of the felt load and squeeze it reads
  /// [s] the use must stay at or above trip_share this long before it trips (0: at once). The
  /// virtual rig's pressure chatter lifts it past the share for a few ms at a time in a steady
  /// hold: its preset trips at 0.85 after 5 ms (shapedLockedVirtualRigGains).
  double dwell_time = 0.0;
  double boost = 1.5;          ///< the tripped target: boost x aim x margin x the felt need
  double hold_time = 0.5;      ///< [s] the raised target is held this long after the last trip
  double relax_time = 1.0;     ///< [s] then it relaxes to the law's target with this time constant
  /// @throw std::invalid_argument naming the first bad field.
  void validate() const;
};

class SlipDetector {
 public:
  explicit SlipDetector(const SlipDetectorSettings& s = SlipDetectorSettings()) : s_(s) { s_.validate(); }

  void reset() {
    load_ = squeeze_ = use_ = raised_ = above_ = 0.0;
    since_trip_ = std::numeric_limits<double>::infinity();
    tripped_ = false;
    trips_ = 0;
  }

  /// One period: the felt load across the grasp axis [N], the felt squeeze per pad [N], the
  /// law's target [N] and its settings; `armed` false (the object not yet lifted) only
  /// follows the readings. Returns the squeeze target to use [N].
  double update(double dt, const Vec2& load, double squeeze, double target, const GripForceSettings& g, bool armed) {
    if (dt != dt_) {  // (the period is constant: the exponentials once)
      dt_ = dt;
      k_ = 1.0 - std::exp(-dt / s_.filter_time);
      relax_ = std::exp(-dt / s_.relax_time);
    }
    const double k = k_;
    load_ += k * (load.norm() - load_);
    squeeze_ += k * (squeeze - squeeze_);
    // a squeeze below the law's floor carries no meaning for the use (contact not yet made)
    use_ = load_ / (2.0 * g.friction_min * std::max(squeeze_, std::max(g.force_min, 1e-6)));
    above_ = s_.enabled && armed && use_ >= s_.trip_share ? above_ + dt : 0.0;
    const bool trip = above_ > 0.0 && above_ >= s_.dwell_time - 1e-9;
    if (trip && !tripped_) ++trips_;
    tripped_ = trip;
    since_trip_ = trip ? 0.0 : since_trip_ + dt;
    if (trip) {
      const double want = s_.boost * g.aim * g.margin * load_ / (2.0 * g.friction_min);
      raised_ = std::max(raised_, std::min(want, g.force_max));
    } else if (since_trip_ > s_.hold_time) {
      raised_ *= relax_;
    }
    return std::max(target, raised_);
  }

  bool tripped() const { return tripped_; }        ///< the use is at or above trip_share now
  bool raising() const { return raised_ > 0.0 && since_trip_ <= s_.hold_time; }  ///< the raised target holds
  double use() const { return use_; }              ///< felt friction use |L| / (2 N mu_min)
  double raised() const { return raised_; }        ///< [N] the slip's target (0: none)
  int trips() const { return trips_; }             ///< rising edges since reset
  const SlipDetectorSettings& settings() const { return s_; }

 private:
  SlipDetectorSettings s_;
  double load_ = 0.0, squeeze_ = 0.0, use_ = 0.0, raised_ = 0.0;
  double above_ = 0.0;  // [s] the use has stood at or above the share this long
  double since_trip_ = std::numeric_limits<double>::infinity();
  bool tripped_ = false;
  int trips_ = 0;
  double dt_ = -1.0, k_ = 0.0, relax_ = 1.0;  // the filter's and the relaxation's factors at dt_
};

/// The detector's settings (core/settings.hpp): the gains' "slip" table.
inline const settings::Table<SlipDetectorSettings>& slipDetectorSettings() {
  using C = SlipDetectorSettings;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "raise the squeeze when the felt friction use says slip (needs regulate_squeeze)"),
      number("trip_share", &C::trip_share, "", closed(1e-3, 1.0), "trips at a felt friction use L / (2 N friction_min) of this"),
      number("filter_time", &C::filter_time, "s", closed(1e-6, 1.0), "low-pass of the felt load and squeeze it reads"),
      number("dwell_time", &C::dwell_time, "s", closed(0.0, 1.0), "the use stands at or above the share this long before it trips"),
      number("boost", &C::boost, "", closed(1.0, 10.0), "tripped target: boost x grip_aim x grip_margin x the felt need"),
      number("hold_time", &C::hold_time, "s", closed(0.0, 100.0), "the raised target holds this long after the last trip"),
      number("relax_time", &C::relax_time, "s", closed(1e-6, 100.0), "then relaxes to the law's with this time constant"),
  };
  return t;
}

inline void SlipDetectorSettings::validate() const {
  if (const auto v = settings::firstViolation(slipDetectorSettings(), *this))
    throw std::invalid_argument("slip detector: slip." + v->first + " = " + v->second);
}

}  // namespace softgrip
