// A hand's bending-angle reference in which every finger follows the same one: K stacked
// copies of a finger's reference (finger-major, model/hand_model.hpp). It refers to the
// finger's generator, which must outlive it. evaluate() does not allocate.
#pragma once

#include "softgrip/control/reference.hpp"

namespace softgrip {

template <int N>
class StackedReferenceT final : public ReferenceGeneratorT<Dynamic> {
 public:
  StackedReferenceT(const ReferenceGeneratorT<N>& finger, int fingers)
      : finger_(finger), fingers_(fingers), n_(finger.n()),
        one_{Vec<N>::Zero(finger.n()), Vec<N>::Zero(finger.n()), Vec<N>::Zero(finger.n())} {
    if (fingers < 1) throw std::invalid_argument("stacked reference: fingers must be >= 1");
  }
  int n() const override { return fingers_ * n_; }
  void evaluate(double t, ReferenceT<Dynamic>& out) const override {
    finger_.evaluate(t, one_);
    for (int i = 0; i < fingers_; ++i) {
      out.q.segment(i * n_, n_) = one_.q;
      out.dq.segment(i * n_, n_) = one_.dq;
      out.ddq.segment(i * n_, n_) = one_.ddq;
    }
  }

 private:
  const ReferenceGeneratorT<N>& finger_;
  int fingers_, n_;
  mutable ReferenceT<N> one_;
};

}  // namespace softgrip
