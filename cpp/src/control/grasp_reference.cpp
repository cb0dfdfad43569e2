#include "softgrip/control/grasp_reference.hpp"

#include <stdexcept>
#include <string>

namespace softgrip {

namespace {
void requirePlaneCurve(const std::shared_ptr<const ReferenceGeneratorT<2>>& curve, const char* which) {
  if (!curve) throw std::invalid_argument(std::string("grasp reference: no ") + which + " curve");
  if (curve->n() != 2)
    throw std::invalid_argument(std::string("grasp reference: the ") + which +
                                " curve needs 2 columns (x, y), it has " + std::to_string(curve->n()));
}
}  // namespace

GraspCurveReference::GraspCurveReference(std::shared_ptr<const ReferenceGeneratorT<2>> locked,
                                         std::shared_ptr<const ReferenceGeneratorT<2>> shaped)
    : locked_(std::move(locked)), shaped_(std::move(shaped)) {
  requirePlaneCurve(locked_, "locked");
  requirePlaneCurve(shaped_, "shaped");
}

void GraspCurveReference::evaluate(double t, GripperReference& out) const {
  JointReferenceT<2> r;  // fixed size: on the stack, no allocation
  locked_->evaluate(t, r);
  out.xL = r.q;
  out.dxL = r.dq;
  out.ddxL = r.ddq;
  shaped_->evaluate(t, r);
  out.xE = r.q;
  out.dxE = r.dq;
  out.ddxE = r.ddq;
}

std::shared_ptr<GraspCurveReference> sinusoidGraspReference(const Vec2& locked_centre,
                                                            const Vec2& locked_amplitude,
                                                            const Vec2& omega, const Vec2& phase,
                                                            const Vec2& shaped) {
  auto locked = std::make_shared<SinusoidReferenceT<2>>(locked_centre, locked_amplitude, omega, phase);
  auto constant = std::make_shared<SinusoidReferenceT<2>>(shaped, Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  return std::make_shared<GraspCurveReference>(std::move(locked), std::move(constant));
}

std::shared_ptr<GraspCurveReference> thesisGraspReference() {
  return sinusoidGraspReference(Vec2(0.010, 0.081), Vec2(0.010, -0.017), Vec2(3.0, 3.0),
                                Vec2::Zero(), Vec2(0.020, 0.0));
}

}  // namespace softgrip
