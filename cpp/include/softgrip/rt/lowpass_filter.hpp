// First-order low-pass filter, discretised exactly for a zero-order-hold input:
// y_k = y_{k-1} + a (x_k - y_{k-1}), a = 1 - exp(-2 pi f_c dt). Used on the flex readings
// (the rig's analogue 30 Hz filter has a digital twin here for boards without one).
#pragma once

#include <cmath>

#include "softgrip/core/types.hpp"

namespace softgrip::rt {

template <int N>
class LowPassFilterT {
 public:
  /// cutoff_hz [Hz] > 0, dt [s] > 0 the sample period.
  LowPassFilterT(double cutoff_hz, double dt) : a_(1.0 - std::exp(-2.0 * M_PI * cutoff_hz * dt)) {}
  const Vec<N>& operator()(const Vec<N>& x) {
    if (!init_) {
      y_ = x;
      init_ = true;
    } else {
      y_ += a_ * (x - y_);
    }
    return y_;
  }
  void reset() { init_ = false; }
  double coefficient() const { return a_; }

 private:
  double a_;
  Vec<N> y_;
  bool init_ = false;
};

}  // namespace softgrip::rt
