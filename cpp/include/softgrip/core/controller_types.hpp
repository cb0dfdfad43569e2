// The types every layer shares about control (they sit at the bottom, in core, so that the
// plant can produce a measurement without knowing any controller): what a controller sees
// (MeasurementT, with an optional TipSample), what it is asked (a JointReferenceT in joint
// space or a TipReference in task space: two types, so that one cannot be passed for the
// other), what a rig provides and a controller reads (SignalMask), why it commanded zero
// (ControllerFault), and the named values it exposes for logging (SignalSet).
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/core/types.hpp"
#include "softgrip/core/record_schema.hpp"

namespace softgrip {

/// Most fingers a hand has (the measurement's tips, the hand frame, the loop's fixed-size
/// buffers and the tip stream's finger ids are sized by it).
constexpr int kMaxFingers = 8;

/// One fingertip position from a tip source (a camera and tracker): where the tip was at
/// capture time t, in the finger base frame (a hand's: in the hand frame). A camera runs at tens of Hz and late, so t is
/// older than the measurement's own t; a frame in which the marker was lost is invalid, and
/// its x must not be used (it is never a stale position passed off as new).
struct TipSample {
  double t = 0.0;             ///< capture time on the measurement's clock [s]
  Vec2 x = Vec2::Zero();      ///< tip [m], finger base frame
  bool valid = false;         ///< false: no tip yet, or the tracker lost the marker
  std::uint32_t seq = 0;      ///< sample number from the source (a new sample has a new seq)
};

/// What a rig provides in its measurement and what a controller reads from it, as bits.
/// The loop refuses to start a controller that reads something the rig does not provide.
enum SignalMask : unsigned {
  kSignalAngles = 1u,     ///< q: flex angles
  kSignalPressures = 2u,  ///< p: chamber pressures
  kSignalRates = 4u,      ///< dq: bending rates (an observer or a perfect simulation)
  kSignalTip = 8u,        ///< tips: camera fingertip samples
};

/// "angles, tip" for a mask (for error messages).
inline std::string signalNames(unsigned mask) {
  std::string out;
  const char* names[] = {"angles", "pressures", "rates", "tip"};
  for (unsigned b = 0; b < 4; ++b)
    if (mask & (1u << b)) out += (out.empty() ? "" : ", ") + std::string(names[b]);
  return out.empty() ? "nothing" : out;
}

/// @throw std::invalid_argument naming what `reads` needs and `provides` lacks.
inline void requireSignals(unsigned provides, unsigned reads, const std::string& controller) {
  const unsigned missing = reads & ~provides;
  if (missing != 0)
    throw std::invalid_argument("controller " + controller + " reads " + signalNames(reads) +
                                ", but the rig provides only " + signalNames(provides) +
                                " (missing: " + signalNames(missing) + ")");
}

/// What the controller sees each period: the rig's sensor readings after calibration.
template <int N>
struct MeasurementT {
  double t = 0.0;  ///< time since start [s]
  Vec<N> q;        ///< measured bending angles (flex sensors) [rad]
  Vec<N> p;        ///< measured chamber pressures [bar]
  /// False when the period has no pressure reading (p then holds zeros, not a measurement):
  /// controllers that learn from the applied torque alpha p (the composite adaptation law)
  /// learn nothing from that period.
  bool has_p = true;
  /// Bending rates [rad/s] when a velocity is known (an observer, or a perfect simulation);
  /// the rig has no velocity sensor, so by default (has_dq = false) controllers
  /// differentiate q themselves through their velocity filter.
  Vec<N> dq;
  bool has_dq = false;
  /// The latest camera tip of each finger from the rig's tip source, finger f (0-based) at
  /// tips[f]: a single finger's in its base frame, a hand's (the gripper's) in the hand frame.
  /// Invalid for a finger without a tip source and beyond the hand's fingers. A fixed array:
  /// copying a measurement never allocates.
  std::array<TipSample, kMaxFingers> tips{};
};

/// Joint-space reference: desired bending angles and their first two time derivatives.
template <int N>
struct JointReferenceT {
  Vec<N> q, dq, ddq;  ///< [rad], [rad/s], [rad/s^2]
};
/// The bending-angle controllers' reference (the joint-space one).
template <int N>
using ReferenceT = JointReferenceT<N>;

/// Task-space reference: desired fingertip position in the finger base frame and its first
/// two time derivatives. Not convertible to or from a JointReferenceT.
struct TipReference {
  Vec2 x = Vec2::Zero();    ///< [m]
  Vec2 dx = Vec2::Zero();   ///< [m/s]
  Vec2 ddx = Vec2::Zero();  ///< [m/s^2]
};

/// Two-finger gripper reference (chapter 7), gripper frame: the locked system x_L (where the
/// held object is: the fingertips' locked coordinate) and the shaped system x_E (tip 1 minus
/// tip 2: the grasp width and the tilt of the line between the tips), each with its first
/// two time derivatives. Not convertible to or from the single-finger references.
struct GripperReference {
  Vec2 xL = Vec2::Zero(), dxL = Vec2::Zero(), ddxL = Vec2::Zero();  ///< [m], [m/s], [m/s^2]
  Vec2 xE = Vec2::Zero(), dxE = Vec2::Zero(), ddxE = Vec2::Zero();  ///< [m], [m/s], [m/s^2]
};

/// How the loop sizes, checks and logs a reference type (one specialisation per type).
template <class Reference>
struct ReferenceTraits;

template <int N>
struct ReferenceTraits<JointReferenceT<N>> {
  static constexpr record::Space space = record::Space::Joint;
  /// Fingers a controller of this space drives unless it says otherwise (a hand's does).
  static constexpr int fingers = 1;
  static JointReferenceT<N> zero(int n) { return {Vec<N>::Zero(n), Vec<N>::Zero(n), Vec<N>::Zero(n)}; }
  static bool finite(const JointReferenceT<N>& r) {
    return r.q.allFinite() && r.dq.allFinite() && r.ddq.allFinite();
  }
  /// The record's reference columns (record_schema.hpp): qd_i, dqd_i, ddqd_i.
  static std::vector<std::string> names(int n) { return record::columnNames(record::referenceColumns(record::Space::Joint, 1, n)); }
  /// Write the reference into `row` (3n values, in the order of names()).
  template <class Row>
  static void write(const JointReferenceT<N>& r, Row&& row) {
    const Eigen::Index n = r.q.size();
    row.segment(0, n) = r.q.transpose();
    row.segment(n, n) = r.dq.transpose();
    row.segment(2 * n, n) = r.ddq.transpose();
  }
};

template <>
struct ReferenceTraits<TipReference> {
  static constexpr record::Space space = record::Space::Tip;
  static constexpr int fingers = 1;
  static TipReference zero(int) { return {}; }
  static bool finite(const TipReference& r) {
    return r.x.allFinite() && r.dx.allFinite() && r.ddx.allFinite();
  }
  /// The record's reference columns: xd_x, xd_y, dxd_x, dxd_y, ddxd_x, ddxd_y.
  static std::vector<std::string> names(int) { return record::columnNames(record::referenceColumns(record::Space::Tip, 1, 2)); }
  template <class Row>
  static void write(const TipReference& r, Row&& row) {
    row.segment(0, 2) = r.x.transpose();
    row.segment(2, 2) = r.dx.transpose();
    row.segment(4, 2) = r.ddx.transpose();
  }
};

template <>
struct ReferenceTraits<GripperReference> {
  static constexpr record::Space space = record::Space::Gripper;
  static constexpr int fingers = 2;
  static GripperReference zero(int) { return {}; }
  static bool finite(const GripperReference& r) {
    return r.xL.allFinite() && r.dxL.allFinite() && r.ddxL.allFinite() && r.xE.allFinite() &&
           r.dxE.allFinite() && r.ddxE.allFinite();
  }
  /// The record's reference columns: xL_ref, yL_ref, dxL_ref, ... ddyE_ref.
  static std::vector<std::string> names(int) {
    return record::columnNames(record::referenceColumns(record::Space::Gripper, 2, 2));
  }
  template <class Row>
  static void write(const GripperReference& r, Row&& row) {
    row.segment(0, 2) = r.xL.transpose();
    row.segment(2, 2) = r.dxL.transpose();
    row.segment(4, 2) = r.ddxL.transpose();
    row.segment(6, 2) = r.xE.transpose();
    row.segment(8, 2) = r.dxE.transpose();
    row.segment(10, 2) = r.ddxE.transpose();
  }
};

/// Why a controller commanded what it did; the supervisor vents on anything but Ok.
/// On a fault the controller commands zero pressure and leaves its internal state
/// (integrators, estimates, filters) untouched, so one bad sample cannot poison it.
enum class ControllerFault {
  Ok = 0,
  NonFiniteMeasurement,  ///< NaN/inf in m.t, m.q, m.p (or m.dq when has_dq)
  NonFiniteReference,    ///< NaN/inf in the reference (r.q, r.dq, r.ddq or r.x, r.dx, r.ddx)
  InvalidTimeStep,       ///< dt not finite or <= 0
};

inline const char* toString(ControllerFault f) {
  switch (f) {
    case ControllerFault::Ok: return "ok";
    case ControllerFault::NonFiniteMeasurement: return "non-finite measurement";
    case ControllerFault::NonFiniteReference: return "non-finite reference";
    case ControllerFault::InvalidTimeStep: return "invalid time step";
  }
  return "unknown";
}

/// Named internal signals of a controller (estimates, sliding variable, Lyapunov value...)
/// for logging. The names are fixed at construction; step() only overwrites the values,
/// which were sized once, so reading or writing them never allocates.
class SignalSet {
 public:
  SignalSet() = default;
  explicit SignalSet(std::vector<std::string> names)
      : names_(std::move(names)), values_(Eigen::VectorXd::Zero(Eigen::Index(names_.size()))) {}
  int size() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& names() const { return names_; }
  const Eigen::VectorXd& values() const { return values_; }
  double operator[](int i) const { return values_[i]; }
  double& operator[](int i) { return values_[i]; }
  void clear() { values_.setZero(); }
  /// Index of a signal by name, -1 when there is none (not for the hot path).
  int index(const std::string& name) const {
    for (int i = 0; i < size(); ++i)
      if (names_[std::size_t(i)] == name) return i;
    return -1;
  }
  /// Write `count` consecutive values starting at `first` (no allocation).
  template <class Derived>
  void set(int first, const Eigen::MatrixBase<Derived>& v) {
    values_.segment(first, v.size()) = v;
  }

 private:
  std::vector<std::string> names_;
  Eigen::VectorXd values_;
};

}  // namespace softgrip
