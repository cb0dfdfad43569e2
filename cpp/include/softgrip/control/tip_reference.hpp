// Fingertip (task-space) references: x_d(t) in the finger base frame [m] with analytic first
// and second derivatives, for the Cartesian controllers (thesis chapter 6). A tip reference is
// a curve in the plane, so it reuses the two-column curve generators of reference.hpp
// (sinusoid, smooth step, spline) with column 0 as x and column 1 as y; what makes it a tip
// reference is its type, TipReference, which no joint controller accepts.
//   thesisTipReference(): x_d = 62 + 33 sin t mm, y_d = 113 + 26.5 sin(t + 1.57) mm (chapter 6).
#pragma once

#include <memory>

#include "softgrip/control/reference.hpp"

namespace softgrip {

class TipReferenceGenerator {
 public:
  virtual ~TipReferenceGenerator() = default;
  /// x_d, dx_d, ddx_d at time t [s] into out. Must not allocate.
  virtual void evaluate(double t, TipReference& out) const = 0;
  TipReference at(double t) const {
    TipReference r;
    evaluate(t, r);
    return r;
  }
};

/// The fingertip following a two-column curve: column 0 is x, column 1 is y [m].
class TipCurveReference final : public TipReferenceGenerator {
 public:
  /// @throw std::invalid_argument when the curve is null or has other than 2 columns.
  explicit TipCurveReference(std::shared_ptr<const ReferenceGeneratorT<2>> curve);
  void evaluate(double t, TipReference& out) const override;
  const ReferenceGeneratorT<2>& curve() const { return *curve_; }

 private:
  std::shared_ptr<const ReferenceGeneratorT<2>> curve_;
};

/// x = centre + amplitude sin(omega t + phase), per axis [m], [m], [rad/s], [rad].
std::shared_ptr<TipCurveReference> ellipseTipReference(const Vec2& centre, const Vec2& amplitude,
                                                       const Vec2& omega, const Vec2& phase);

/// The chapter-6 path of the thesis, as printed: x_d = 62 + 33 sin t mm,
/// y_d = 113 + 26.5 sin(t + 1.57) mm. It leaves the reach of the 67 + 77 mm thesis finger
/// (softgrip workspace --thesis 6 reports where).
std::shared_ptr<TipCurveReference> thesisTipReference();

}  // namespace softgrip
