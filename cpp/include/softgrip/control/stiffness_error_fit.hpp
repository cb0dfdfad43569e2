// The told model's stiffness error, identified in free motion (docs/control.md, "Made, held,
// placed", "A baseline that follows the pose").
//
// A finger that touches nothing, in slow motion, bends where alpha p = K q + G(q) + D dq. Read
// through the told model (K_0, G_0, D_0), its pressures leave the joint torque
//     e = alpha p - K_0 q - G_0(q) - D_0 dq = (K - K_0) q + (G - G_0) + (D - D_0) dq,
// the model's error, whatever force the controller asked for. Per segment j it is fitted by a
// line through the origin, e_j = dK_j q_j: dK_j = <e_j q_j> / <q_j^2>, the averages taken as
// the free-motion baseline's (the mean of every sample until `memory` has passed, then a
// low-pass of that time). The through-origin line needs no excitation (one slope per segment,
// read at any bend away from q = 0) and takes an error of the masses as the part of the
// stiffness error it looks like at these bends: on the thesis finger the gravity torque is
// under a tenth of K q at the open start's bend. A constant or a damping error is not a
// stiffness error; the caller keeps the error's value at the touch and adds only the change
// dK (q - q_touch) of it along the pose. The pads press before the contact is declared (on
// the ideal plant 0.12 s before, and those samples took 11 % off segment 1's slope), so the
// caller stops adding samples once the pads feel the object (GraspSequence::pressing()), and
// the slope used in contact is read from the averages as they stood held_back of samples
// earlier (the pads touch before they feel it). No allocation.
#pragma once

#include <algorithm>
#include <cmath>

#include "softgrip/core/types.hpp"

namespace softgrip {

class StiffnessErrorFit {
 public:
  /// held_back [s]: stiffnessErrorHeldBack() reads the averages as they stood at least this
  /// long ago (the pads touch before the contact is declared; those samples are not free).
  void reset(double held_back = 0.0) {
    eq_.setZero();
    qq_.setZero();
    age_ = since_snap_ = 0.0;
    held_back_ = held_back;
    snaps_ = 0;
  }

  /// One free-motion sample: the joint torque error e [N m] at the angles q [rad], dt [s]
  /// after the last; memory [s] the averages' time constant (inf: every sample alike).
  void add(double dt, double memory, const Vec2& e, const Vec2& q) {
    age_ += dt;
    const double a = std::min(1.0, dt / std::min(memory, age_));
    eq_ += a * (e.cwiseProduct(q) - eq_);
    qq_ += a * (q.cwiseProduct(q) - qq_);
    since_snap_ += dt;
    // a snapshot every held_back / (kSnaps - 1): the oldest of kSnaps is held_back or more old
    if (since_snap_ >= held_back_ / (kSnaps - 1) - 1e-12) {
      for (int k = kSnaps - 1; k > 0; --k) snap_[k] = snap_[k - 1];
      snap_[0] = {eq_, qq_};
      snaps_ = std::min(kSnaps, snaps_ + 1);
      since_snap_ = 0.0;
    }
  }

  /// dK = K - K_0 per segment [N m/rad] from every sample so far.
  Vec2 stiffnessError() const { return slope(eq_, qq_); }
  /// dK from the samples at least held_back old; 0 before there are any.
  Vec2 stiffnessErrorHeldBack() const {
    if (snaps_ < kSnaps) return Vec2::Zero();
    return slope(snap_[kSnaps - 1].eq, snap_[kSnaps - 1].qq);
  }

  double age() const { return age_; }  ///< [s] of free motion seen

 private:
  static constexpr int kSnaps = 5;
  static constexpr double kMinSquare = 1e-6;  // [rad^2]
  // 0 for a segment that has not been bent (its q^2 average below (1 mrad)^2): no slope there
  static Vec2 slope(const Vec2& eq, const Vec2& qq) {
    Vec2 dK;
    for (int j = 0; j < 2; ++j) dK[j] = qq[j] > kMinSquare ? eq[j] / qq[j] : 0.0;
    return dK;
  }
  struct Snapshot {
    Vec2 eq = Vec2::Zero(), qq = Vec2::Zero();
  };
  Vec2 eq_ = Vec2::Zero(), qq_ = Vec2::Zero();
  double age_ = 0.0, since_snap_ = 0.0, held_back_ = 0.0;
  Snapshot snap_[kSnaps];
  int snaps_ = 0;
};

}  // namespace softgrip
