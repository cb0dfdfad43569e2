// Shared helpers of the model tests: random configurations and finite differences.
#pragma once

#include <random>

#include "softgrip/model.hpp"

namespace softgrip::test {

/// Angles that exercise every branch of the PCC functions: 0, +-1e-9, +-1e-4, the series
/// threshold from both sides, large and negative bends.
inline std::vector<double> specialAngles() {
  return {0.0, 1e-9, -1e-9, 1e-4, -1e-4, 0.29999, 0.30001, -0.3, 0.8, -1.2, 2.5, 3.1, -3.0};
}

inline FingerModel randomModel(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.5, 1.5);
  Eigen::VectorXd L(n), mu(n), K(n), D(n), a(n);
  for (int i = 0; i < n; ++i) {
    L[i] = 0.07 * u(rng);
    mu[i] = 0.02 * u(rng);
    K[i] = 0.07 * u(rng);
    D[i] = 0.003 * u(rng);
    a[i] = 0.07 * u(rng);
  }
  return FingerModel(L, mu, K, D, a, Vec2(0.3 * u(rng), 9.81));
}

}  // namespace softgrip::test
