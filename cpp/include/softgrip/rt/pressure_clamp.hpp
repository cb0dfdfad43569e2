// Saturates chamber pressure commands to [0, p_max] per channel with the one rule
// (core/pressure_limits.hpp: a non-finite command becomes 0 bar, vented), and counts how
// often it had to.
#pragma once

#include "softgrip/core/pressure_limits.hpp"
#include "softgrip/core/types.hpp"

namespace softgrip::rt {

template <int N>
class PressureClampT {
 public:
  explicit PressureClampT(const Vec<N>& p_max) : p_max_(p_max), out_(p_max) {}
  /// p [bar] -> clamped p [bar] (into a buffer sized once: no allocation for any N); counts
  /// how many channels it had to change.
  const Vec<N>& operator()(const Vec<N>& p) {
    for (int i = 0; i < p.size(); ++i) {
      out_[i] = clampPressure(p[i], p_max_[i]);
      if (out_[i] != p[i]) ++clamped_;  // (NaN != anything: a vented NaN counts)
    }
    return out_;
  }
  const Vec<N>& pMax() const { return p_max_; }
  long clampedCount() const { return clamped_; }

 private:
  Vec<N> p_max_, out_;
  long clamped_ = 0;
};

}  // namespace softgrip::rt
