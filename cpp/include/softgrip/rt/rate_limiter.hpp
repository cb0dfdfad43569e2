// Limits how fast a command may change: |u_k - u_{k-1}| <= r_max * dt per channel
// (protects valves and the elastomer from pressure steps). Venting bypasses it: the
// supervisor calls reset(0) so that 0 bar is reached at once.
#pragma once

#include "softgrip/core/types.hpp"

namespace softgrip::rt {

template <int N>
class RateLimiterT {
 public:
  /// r_max [unit/s] per channel (> 0); the initial output is `start`.
  RateLimiterT(const Vec<N>& r_max, const Vec<N>& start) : r_max_(r_max), last_(start) {}
  /// u [unit], dt [s] -> rate-limited u.
  const Vec<N>& operator()(const Vec<N>& u, double dt) {
    for (int i = 0; i < u.size(); ++i) {
      const double step = r_max_[i] * dt;
      const double d = u[i] - last_[i];
      last_[i] += d > step ? step : (d < -step ? -step : d);
    }
    return last_;
  }
  void reset(const Vec<N>& u) { last_ = u; }
  const Vec<N>& last() const { return last_; }

 private:
  Vec<N> r_max_;
  Vec<N> last_;
};

}  // namespace softgrip::rt
