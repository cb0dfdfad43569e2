// The flex sensor's first-order low-pass (core/lowpass.hpp: the one definition the virtual
// rig and the Python sensor chain use too) as a filter over n channels that starts on its
// first input. The rig's analogue 30 Hz filter has a digital twin here for boards without one.
#pragma once

#include "softgrip/core/lowpass.hpp"
#include "softgrip/core/types.hpp"

namespace softgrip::rt {

template <int N>
class LowPassFilterT {
 public:
  /// cutoff_hz [Hz] (0: no filter), dt [s] > 0 the sample period.
  LowPassFilterT(double cutoff_hz, double dt) : a_(lowPassCoefficient(cutoff_hz, dt)) {}
  const Vec<N>& operator()(const Vec<N>& x) {
    if (!init_) {
      y_ = x;
      init_ = true;
    } else {
      for (Eigen::Index i = 0; i < y_.size(); ++i) y_[i] = lowPassStep(y_[i], x[i], a_);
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
