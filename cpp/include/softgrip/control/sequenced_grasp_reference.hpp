// A gripper reference on a grasp sequence's clock (grasp_sequence.hpp): the path stands at
// its start while the grasp is made (Close, Load), runs from its own t = 0 when the hold
// begins, is taken back to its start by a minimum-jerk move while placing, and stands there
// again while the object is released. The path itself is any GraspReferenceGenerator. It reads
// the sequence as the controller left it after the last period (one period behind, as any
// reference is evaluated before the controller's step).
#pragma once

#include <memory>
#include <stdexcept>

#include "softgrip/control/grasp_reference.hpp"
#include "softgrip/control/grasp_sequence.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"

namespace softgrip {

class SequencedGraspReference final : public GraspReferenceGenerator {
 public:
  /// `sequence` (a controller's) must outlive this reference; its place_time sets the move.
  SequencedGraspReference(std::shared_ptr<const GraspReferenceGenerator> path, const GraspSequence& sequence)
      : path_(std::move(path)), seq_(sequence) {
    if (!path_) throw std::invalid_argument("SequencedGraspReference: the path is null");
  }

  void evaluate(double t, GripperReference& out) const override {
    const GraspPhase ph = seq_.phase();
    if (ph == GraspPhase::Hold) return path_->evaluate(t - seq_.holdStart(), out);
    path_->evaluate(0.0, out);
    standStill(out);
    if (ph != GraspPhase::Place) return;
    // Minimum jerk from where the path was when placing began back to its start.
    GripperReference from;
    path_->evaluate(seq_.placeStart() - seq_.holdStart(), from);
    const double T = seq_.settings().place_time, s = std::min(1.0, std::max(0.0, (t - seq_.placeStart()) / T));
    const double pos = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    const double vel = 30.0 * s * s * (1.0 - s) * (1.0 - s) / T;
    const double acc = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (T * T);
    const Vec2 d = out.xL - from.xL;
    out.xL = from.xL + pos * d;
    out.dxL = vel * d;
    out.ddxL = acc * d;
  }

 private:
  static void standStill(GripperReference& r) {
    r.dxL.setZero();
    r.ddxL.setZero();
    r.dxE.setZero();
    r.ddxE.setZero();
  }
  std::shared_ptr<const GraspReferenceGenerator> path_;
  const GraspSequence& seq_;
};

/// `path` as `controller` follows it: on its grasp sequence's clock when it makes its grasp
/// (a shaped-locked controller with the sequence enabled), else `path` itself.
inline std::shared_ptr<const GraspReferenceGenerator> onGraspClock(
    const GripperControllerT& controller, std::shared_ptr<const GraspReferenceGenerator> path) {
  const auto* sl = dynamic_cast<const ShapedLockedController*>(&controller);
  if (sl == nullptr || !sl->gains().sequence.enabled) return path;
  return std::make_shared<SequencedGraspReference>(std::move(path), sl->sequence());
}

}  // namespace softgrip
