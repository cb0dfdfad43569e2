// The one rule for a chamber pressure command [bar]: the actuators are unidirectional and
// burst above p_max, so a command lies in [0, p_max]; a non-finite command is no command at
// all and becomes 0 bar (vented), never p_max. In core because every layer that turns a
// command into a pressure applies it: the rig's supervisor (rt/pressure_clamp.hpp), the
// virtual rig's valve and the ideal rig.
#pragma once

#include <cmath>

#include "softgrip/core/types.hpp"

namespace softgrip {

/// p_bar clamped into [0, p_max_bar]; NaN and +-inf give 0.
inline double clampPressure(double p_bar, double p_max_bar) {
  if (!std::isfinite(p_bar)) return 0.0;
  return p_bar < 0.0 ? 0.0 : (p_bar > p_max_bar ? p_max_bar : p_bar);
}

/// clampPressure per channel, with channel i's own limit p_max_bar[i].
template <int N>
Vec<N> clampPressure(const Vec<N>& p_bar, const Vec<N>& p_max_bar) {
  Vec<N> out(p_bar.size());
  for (Eigen::Index i = 0; i < p_bar.size(); ++i) out[i] = clampPressure(p_bar[i], p_max_bar[i]);
  return out;
}

/// clampPressure per channel, one limit for all.
template <int N>
Vec<N> clampPressure(const Vec<N>& p_bar, double p_max_bar) {
  Vec<N> out(p_bar.size());
  for (Eigen::Index i = 0; i < p_bar.size(); ++i) out[i] = clampPressure(p_bar[i], p_max_bar);
  return out;
}

}  // namespace softgrip
