// Eigen aliases shared by every layer. N is the number of PCC segments: a fixed N (2 for the
// thesis finger) gives stack-allocated fixed-size matrices on the hot path; softgrip::Dynamic
// serves any n at run time.
#pragma once

#include <Eigen/Core>

namespace softgrip {

constexpr int Dynamic = Eigen::Dynamic;

/// k * N at compile time, or Dynamic when N is Dynamic.
constexpr int times(int k, int N) { return N == Dynamic ? Dynamic : k * N; }

template <int N> using Vec = Eigen::Matrix<double, N, 1>;
template <int N> using Mat = Eigen::Matrix<double, N, N>;
template <int N> using Mat2N = Eigen::Matrix<double, 2, N>;
/// Jacobians of all n mass points stacked: rows 2i, 2i+1 belong to segment i.
template <int N> using MatStack = Eigen::Matrix<double, times(2, N), N>;
/// Dynamic regressor, n x 3n (columns: masses, stiffnesses, dampings).
template <int N> using RegressorMat = Eigen::Matrix<double, N, times(3, N)>;
template <int N> using ThetaVec = Eigen::Matrix<double, times(3, N), 1>;

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

}  // namespace softgrip
