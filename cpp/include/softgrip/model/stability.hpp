// How small an explicit RK4 step must be for the PCC finger.
//
// The point-mass model is stiff: with the masses at the arc's centres of mass the smallest
// eigenvalue of M(q) is tiny near the straight finger (the centre of mass barely moves when a
// segment bends), so the damped fast mode decays at a rate lambda = eig(M^-1 D) of up to
// ~4e4 1/s for the thesis finger (q = 0), against ~22 1/s for the mode that matters.
// RK4 is stable for h*lambda < 2.78 on the negative real axis and h*omega < 2.83 on the
// imaginary one, so an integrator step of 1 ms needs about 14 RK4 sub-steps there.
#pragma once

#include <Eigen/Eigenvalues>
#include <cmath>

#include "softgrip/model/dynamics.hpp"

namespace softgrip {

/// Largest rate of the linearised finger [1/s] at configuration q: the larger of the fastest
/// damping rate eig(M^-1 (D + c J^T J)) and the fastest frequency sqrt(eig(M^-1 (K + k J^T J)))
/// for an optional extra tip stiffness k [N/m] and damping c [N s/m] (a contact).
template <int N>
double fastestRate(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q,
                   double tip_stiffness = 0.0, double tip_damping = 0.0) {
  computeKinematics(model, data, q);
  const int n = model.n();
  Vec<N> zero = Vec<N>::Zero(n);
  computeDynamics(model, data, q, zero);
  const Mat<N> JtJ = data.J_tip.transpose() * data.J_tip;
  Mat<N> D = model.damping.asDiagonal();
  Mat<N> K = model.stiffness.asDiagonal();
  D += tip_damping * JtJ;
  K += tip_stiffness * JtJ;
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat<N>> ed(D, data.M, Eigen::EigenvaluesOnly);
  Eigen::GeneralizedSelfAdjointEigenSolver<Mat<N>> ek(K, data.M, Eigen::EigenvaluesOnly);
  const double lambda = ed.eigenvalues().cwiseAbs().maxCoeff();
  const double omega = std::sqrt(ek.eigenvalues().cwiseAbs().maxCoeff());
  return std::max(lambda, omega);
}

/// Number of RK4 sub-steps that keep a step of dt [s] stable (h * rate <= 2, a margin of
/// ~30 % on the stability boundary), taking the worst of q = 0 (the stiffest configuration
/// of a PCC finger) and the given configuration.
template <int N>
int rk4Substeps(const FingerModelT<N>& model, const Vec<N>& q, double dt,
                double tip_stiffness = 0.0, double tip_damping = 0.0) {
  FingerDataT<N> data(model);
  const Vec<N> zero = Vec<N>::Zero(model.n());
  const double rate = std::max(fastestRate(model, data, zero, tip_stiffness, tip_damping),
                               fastestRate(model, data, q, tip_stiffness, tip_damping));
  return std::max(1, static_cast<int>(std::ceil(dt * rate / 2.0)));
}

}  // namespace softgrip
