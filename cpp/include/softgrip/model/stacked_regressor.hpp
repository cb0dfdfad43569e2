// The dynamic regressor of a whole log at once (thesis eqs. 3-21 to 3-24): the equations of
// all samples stacked, for least-squares identification without a Python loop per sample.
// Model layer: it needs only the regressor (model/regressor.hpp).
#pragma once

#include <stdexcept>

#include "softgrip/model/regressor.hpp"

namespace softgrip {

/// Rows k*n + i hold Y_d(q_k, dq_k, dq_k, ddq_k) row i: shape (k*n, 3n), columns
/// [masses, K, D] (N m per unit parameter). Q, DQ, DDQ: (k, n) [rad, rad/s, rad/s^2].
/// The mass columns summed with the known masses give M ddq + C dq + G (eq. 3-24, negated).
/// @throw std::invalid_argument when the shapes disagree.
template <int N>
Eigen::MatrixXd stackedRegressor(const FingerModelT<N>& model, const Eigen::MatrixXd& Q,
                                 const Eigen::MatrixXd& DQ, const Eigen::MatrixXd& DDQ) {
  const int n = model.n();
  const Eigen::Index K = Q.rows();
  if (Q.cols() != n || DQ.rows() != K || DQ.cols() != n || DDQ.rows() != K || DDQ.cols() != n)
    throw std::invalid_argument("stackedRegressor: q, dq, ddq must all be (k, n)");
  FingerDataT<N> data(model);
  Vec<N> q(n), dq(n), ddq(n);
  Eigen::MatrixXd Y(K * n, 3 * n);
  for (Eigen::Index k = 0; k < K; ++k) {
    q = Q.row(k).transpose();
    dq = DQ.row(k).transpose();
    ddq = DDQ.row(k).transpose();
    Y.middleRows(k * n, n) = dynamicRegressor(model, data, q, dq, dq, ddq);
  }
  return Y;
}

}  // namespace softgrip
