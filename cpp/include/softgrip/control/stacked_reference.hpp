// A hand's bending-angle reference from its fingers' own: finger i's reference on segments
// i n .. i n + n - 1 (finger-major, model/hand_model.hpp), every finger of n segments; K copies
// of one finger's reference when every finger follows the same. It refers to the fingers'
// generators, which must outlive it. evaluate() does not allocate.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/control/reference.hpp"

namespace softgrip {

template <int N>
class StackedReferenceT final : public ReferenceGeneratorT<Dynamic> {
 public:
  /// Every one of `fingers` fingers follows `finger`.
  StackedReferenceT(const ReferenceGeneratorT<N>& finger, int fingers)
      : StackedReferenceT(std::vector<const ReferenceGeneratorT<N>*>(std::size_t(std::max(fingers, 0)), &finger)) {}
  /// Finger i follows *fingers[i]; at least one, all of the same segment count.
  explicit StackedReferenceT(std::vector<const ReferenceGeneratorT<N>*> fingers)
      : fingers_(std::move(fingers)), n_(fingers_.empty() ? 0 : fingers_.front()->n()),
        one_{Vec<N>::Zero(n_), Vec<N>::Zero(n_), Vec<N>::Zero(n_)} {
    if (fingers_.empty()) throw std::invalid_argument("stacked reference: fingers must be >= 1");
    for (std::size_t i = 0; i < fingers_.size(); ++i)
      if (fingers_[i]->n() != n_)
        throw std::invalid_argument("stacked reference: finger " + std::to_string(i + 1) + " has " +
                                    std::to_string(fingers_[i]->n()) + " segments, finger 1 " + std::to_string(n_));
  }
  int n() const override { return int(fingers_.size()) * n_; }
  void evaluate(double t, ReferenceT<Dynamic>& out) const override {
    for (std::size_t i = 0; i < fingers_.size(); ++i) {
      // (one evaluation when every finger follows the same generator)
      if (i == 0 || fingers_[i] != fingers_[i - 1]) fingers_[i]->evaluate(t, one_);
      const Eigen::Index at = Eigen::Index(i) * n_;
      out.q.segment(at, n_) = one_.q;
      out.dq.segment(at, n_) = one_.dq;
      out.ddq.segment(at, n_) = one_.ddq;
    }
  }

 private:
  std::vector<const ReferenceGeneratorT<N>*> fingers_;
  int n_;
  mutable ReferenceT<N> one_;
};

}  // namespace softgrip
