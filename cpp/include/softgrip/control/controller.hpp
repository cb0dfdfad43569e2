// The one controller interface of softgrip (libfranka style: the loop owns time, the
// controller maps a measurement and a reference to a command). The same object runs in
// simulation (closed-loop simulator) and on the rig (softgrip-rig's RigLoop).
//
// A controller is typed by the space of its reference (libfranka's typed control spaces):
// ControllerT<N> follows bending angles (JointReferenceT), TipControllerT<N> the fingertip
// (TipReference). The two step() signatures differ, so a tip reference handed to a joint
// controller does not compile (tests/cpp/control/typed_reference_check.cmake shows it).
// Each declares which measurement signals it reads (ros2_control's declared interfaces);
// the loops check at start that the rig provides them.
#pragma once

#include <string>
#include <vector>

#include "softgrip/core/controller_types.hpp"

namespace softgrip {

/// What every controller has, whatever its reference space. Nothing here allocates per step.
template <int N>
class ControllerBaseT {
 public:
  virtual ~ControllerBaseT() = default;
  /// Forget all internal state (integrators, estimates) and start from this measurement.
  virtual void reset(const MeasurementT<N>& m) = 0;
  /// Fault raised by the last step (non-finite input -> zero pressure and a fault).
  virtual ControllerFault fault() const = 0;
  virtual std::string name() const = 0;
  /// Internal signals after the last step (read-only, for logging).
  virtual const SignalSet& signals() const = 0;
  /// Number of segments the controller was built for.
  virtual int n() const = 0;
  /// The measurement signals step() reads (SignalMask bits). Default: angles only.
  virtual unsigned reads() const { return kSignalAngles; }
};

/// A controller whose reference is of type `Reference`. step() must not allocate.
template <int N, class Reference>
class ControllerForT : public ControllerBaseT<N> {
 public:
  using ReferenceType = Reference;
  /// One control period: returns chamber pressure commands [bar], in [0, p_max].
  /// dt [s] is the time since the previous call (the nominal period on the first call).
  virtual const Vec<N>& step(double dt, const MeasurementT<N>& m, const Reference& r) = 0;
  /// The fingers K it drives (n() = K x segments per finger, finger-major): the loop runs it
  /// for that K only. Default: its reference space's (one finger; the gripper's two).
  virtual int fingers() const { return ReferenceTraits<Reference>::fingers; }
};

/// Bending-angle (joint-space) controller: PID, adaptive-sliding.
template <int N>
using ControllerT = ControllerForT<N, JointReferenceT<N>>;
/// Fingertip (task-space) controller: Cartesian adaptive Jacobian, feedback linearisation.
template <int N>
using TipControllerT = ControllerForT<N, TipReference>;

/// Two-finger gripper controller (chapter 7): the measurement stacks both fingers' segments,
/// q = (finger 1 segment 1, segment 2, finger 2 segment 1, segment 2), likewise p and the
/// command; m.tips[0], m.tips[1] are the fingers' camera tips in the gripper frame.
using GripperControllerT = ControllerForT<4, GripperReference>;

}  // namespace softgrip
