#include "softgrip/control/tip_reference.hpp"

#include <stdexcept>

namespace softgrip {

TipCurveReference::TipCurveReference(std::shared_ptr<const ReferenceGeneratorT<2>> curve)
    : curve_(std::move(curve)) {
  if (!curve_) throw std::invalid_argument("tip reference: no curve");
  if (curve_->n() != 2)
    throw std::invalid_argument("tip reference: the curve needs 2 columns (x, y), it has " +
                                std::to_string(curve_->n()));
}

void TipCurveReference::evaluate(double t, TipReference& out) const {
  JointReferenceT<2> r;  // fixed size: on the stack, no allocation
  curve_->evaluate(t, r);
  out.x = r.q;
  out.dx = r.dq;
  out.ddx = r.ddq;
}

std::shared_ptr<TipCurveReference> ellipseTipReference(const Vec2& centre, const Vec2& amplitude,
                                                       const Vec2& omega, const Vec2& phase) {
  return std::make_shared<TipCurveReference>(
      std::make_shared<SinusoidReferenceT<2>>(centre, amplitude, omega, phase));
}

std::shared_ptr<TipCurveReference> thesisTipReference() {
  return ellipseTipReference(Vec2(0.062, 0.113), Vec2(0.033, 0.0265), Vec2(1.0, 1.0),
                             Vec2(0.0, 1.57));
}

}  // namespace softgrip
