// HandRigT: a simulated hand of K fingers (model/hand_model.hpp), each its own virtual rig
// (true finger, valves, sensors, noise seed, external forces in its base frame), sampled
// together at the hand's rate. The fingers are stacked in depth and do not touch each other;
// a held object is the two-finger GripperRig's (plant/gripper_rig.hpp) until the grasp is
// K-generic.
//
// Every stacked vector (q, p, the command, the measurement) is finger-major,
// HandModelT::index(finger, segment); tips and tip forces are (x1, y1, x2, y2, ...) in the hand
// frame. A hand rig is a closed-loop plant of K n segments (control/rig_concept.hpp), so the
// one closed-loop simulator runs it. advance() does not allocate.
#pragma once

#include <vector>

#include "softgrip/model/hand_model.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip {

struct HandRigConfig {
  double sample_rate = 1000.0;  ///< [Hz] every finger's sample rate (the hand samples all at once)
  /// One config per finger; empty: the defaults for every finger, finger i with seed i + 1 (so
  /// that the fingers' noise differs). A finger's sample_rate must equal the hand's.
  std::vector<VirtualRigConfig> finger;
  /// The fingers' configs for a hand of `fingers` fingers (fills in the defaults).
  /// @throw InvalidRigConfig naming the key ("finger2.sample_rate", "finger3.flex_noise").
  HandRigConfig resolved(int fingers) const;
};

template <int N>
class HandRigT {
 public:
  /// @throw InvalidRigConfig naming the key of a bad config value.
  HandRigT(const HandModelT<N>& truth, const HandRigConfig& cfg);

  int fingers() const { return truth_.fingers(); }
  /// Rest at q0 (K n stacked angles [rad]), chambers vented, t = 0.
  void reset(const Vec<Dynamic>& q0);
  /// The same with the chambers at p0 [bar] and the valves holding it.
  void reset(const Vec<Dynamic>& q0, const Vec<Dynamic>& p0);
  /// Valve commands (K n, stacked) [bar], held until the next call.
  void setCommand(const Vec<Dynamic>& p);
  /// One sample period of every finger.
  void advance();

  /// Stacked flex angles and pressures of every finger; tips[i] = finger i's camera sample in
  /// the hand frame (invalid when that finger's camera is off), as GripperRig's.
  const MeasurementT<Dynamic>& measurement() const { return meas_; }
  /// Angles and pressures; the tips only when every finger's camera is on.
  unsigned provides() const;

  // --- truth, for analysis ----------------------------------------------------------------
  double time() const { return rigs_[0].time(); }
  const Vec<Dynamic>& q() const { return q_; }
  const Vec<Dynamic>& dq() const { return dq_; }
  const Vec<Dynamic>& chamberPressure() const { return p_; }
  const Vec<Dynamic>& command() const { return cmd_; }
  /// True tips (x1, y1, ..., xK, yK) [m] in the hand frame, with base and junction deflection.
  const Vec<Dynamic>& tip() const { return tips_; }
  /// The external forces on the tips (x1, y1, ...) [N], hand frame.
  const Vec<Dynamic>& tipForce() const { return tip_forces_; }
  const HandModelT<N>& truth() const { return truth_; }
  const HandRigConfig& config() const { return cfg_; }
  const VirtualRigT<N>& finger(int i) const { return rigs_.at(std::size_t(i)); }

 private:
  void checkSize(const Vec<Dynamic>& v, const char* what) const;
  void gather();

  HandModelT<N> truth_;
  HandRigConfig cfg_;
  std::vector<VirtualRigT<N>> rigs_;
  std::vector<Vec<N>> slice_;  ///< one finger's share of a stacked vector (sized once)
  MeasurementT<Dynamic> meas_;
  Vec<Dynamic> q_, dq_, p_, cmd_, tips_, tip_forces_;
};

extern template class HandRigT<2>;
extern template class HandRigT<Dynamic>;
using HandRig = HandRigT<2>;

}  // namespace softgrip
