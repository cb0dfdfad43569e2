// A fast simulator for the stiff PCC finger, for output-error identification and validation.
//
// Explicit RK4 needs ~20 sub-steps per millisecond because of the tiny smallest eigenvalue
// of M(q) (docs/model.md). Here the L-stable two-stage Rosenbrock/W-method ROS2 (Verwer,
// Spee, Blom and Hundsdorfer, SIAM J. Sci. Comput. 20, 1999), second order for any
// approximate Jacobian, takes one step per sample and damps the fast mode exactly as the
// physics does. With y = (q, v) and the eq. (3-19) acceleration a(q, v, p):
//   (I - g h J) k1 = f(t_n, y_n)
//   (I - g h J) k2 = f(t_n + h, y_n + h k1) - 2 k1,     y_{n+1} = y_n + h (3 k1 + k2) / 2,
// g = 1 + 1/sqrt(2), and J = [[0, I], [-M^-1 K, -M^-1 (D + C)]] (the stiff part exactly).
// The block structure reduces each stage to one n x n solve with
//   S = M + g h (D + C) + g^2 h^2 K:   S k_v = M r_v - g h K r_q,   k_q = r_q + g h k_v.
#pragma once

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "softgrip/model/dynamics.hpp"

namespace softgrip {

/// Angles (k, n) [rad] at the k samples of `pressure` (k, n) [bar] spaced dt [s], from rest
/// state (q0, dq0) at sample 0. Pressure is interpolated linearly between samples (the
/// sensors sample a continuous chamber pressure). `substeps` ROS2 steps per sample.
template <int N>
Eigen::MatrixXd simulateRosenbrock(const FingerModelT<N>& model, const Vec<N>& q0,
                                   const Vec<N>& dq0, const Eigen::MatrixXd& pressure,
                                   double dt, int substeps = 1) {
  const int n = model.n();
  const Eigen::Index K = pressure.rows();
  if (pressure.cols() != n) throw std::invalid_argument("simulateRosenbrock: pressure must be (k, n)");
  if (!(dt > 0.0) || substeps < 1) throw std::invalid_argument("simulateRosenbrock: dt > 0, substeps >= 1");
  const double g = 1.0 + 1.0 / std::sqrt(2.0);
  const double h = dt / substeps;
  FingerDataT<N> data(model);
  Eigen::PartialPivLU<Mat<N>> lu(n);
  Mat<N> S(n, n), M(n, n);
  const Mat<N> Dm = model.damping.asDiagonal(), Km = model.stiffness.asDiagonal();
  Vec<N> q = q0, v = dq0, p0(n), p1(n), k1q(n), k1v(n), k2q(n), k2v(n), qs(n), vs(n), r(n);
  Eigen::MatrixXd out(K, n);
  if (K == 0) return out;
  out.row(0) = q.transpose();
  for (Eigen::Index k = 0; k + 1 < K; ++k) {
    for (int s = 0; s < substeps; ++s) {
      const double u0 = double(s) / substeps, u1 = double(s + 1) / substeps;
      p0 = (1.0 - u0) * pressure.row(k).transpose() + u0 * pressure.row(k + 1).transpose();
      p1 = (1.0 - u1) * pressure.row(k).transpose() + u1 * pressure.row(k + 1).transpose();
      // Stage 1 at y_n: r_q = v, M r_v = rhs (forwardDynamics leaves rhs = M a in data).
      forwardDynamics(model, data, q, v, p0);
      M = data.M;
      S = M + g * h * (data.C + Dm) + (g * g * h * h) * Km;
      lu.compute(S);
      r = data.rhs - g * h * model.stiffness.cwiseProduct(v);
      k1v = lu.solve(r);
      k1q = v + g * h * k1v;
      // Stage 2 at y_n + h k1 with the input at t_n + h: r = f(.) - 2 k1.
      qs = q + h * k1q;
      vs = v + h * k1v;
      forwardDynamics(model, data, qs, vs, p1);
      r = M * (data.ddq - 2.0 * k1v) - g * h * model.stiffness.cwiseProduct(vs - 2.0 * k1q);
      k2v = lu.solve(r);
      k2q = (vs - 2.0 * k1q) + g * h * k2v;
      q += h * (1.5 * k1q + 0.5 * k2q);
      v += h * (1.5 * k1v + 0.5 * k2v);
    }
    out.row(k + 1) = q.transpose();
  }
  return out;
}

}  // namespace softgrip
