// Saturates chamber pressure commands to [0, p_max] per channel (the actuators are
// unidirectional and burst above p_max). A non-finite command becomes 0 bar (vented).
#pragma once

#include <cmath>

#include "softgrip/core/types.hpp"

namespace softgrip::rt {

template <int N>
class PressureClampT {
 public:
  explicit PressureClampT(const Vec<N>& p_max) : p_max_(p_max) {}
  /// p [bar] -> clamped p [bar]; counts how many channels it had to change.
  Vec<N> operator()(const Vec<N>& p) {
    Vec<N> out = p;
    for (int i = 0; i < p.size(); ++i) {
      double v = p[i];
      if (!std::isfinite(v)) v = 0.0;
      v = v < 0.0 ? 0.0 : (v > p_max_[i] ? p_max_[i] : v);
      if (v != p[i]) ++clamped_;
      out[i] = v;
    }
    return out;
  }
  const Vec<N>& pMax() const { return p_max_; }
  long clampedCount() const { return clamped_; }

 private:
  Vec<N> p_max_;
  long clamped_ = 0;
};

}  // namespace softgrip::rt
