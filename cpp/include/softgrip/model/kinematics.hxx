// Implementation of kinematics.hpp (header-only: templates on the segment count N).
//
// Jacobian of a point p on segment i whose chord from the segment base is w(q_i):
//   dp/dq_j = t'_j + E (p - end_j)   for j < i   (q_j reshapes segment j and turns all beyond)
//   dp/dq_i = w'(q_i)
// with t_j the chord of segment j, end_j its end point and E v = (v_y, -v_x) the derivative
// of R(phi) v in phi. Differentiating once more in time (E and R commute in the plane):
//   dJ[:,j] = t''_j dq_j + dphi_j E t'_j + sum_{j<k<i} (-dphi_k t_k + dq_k E t'_k)
//             + (-dphi_i w + dq_i E w')                                 for j < i
//   dJ[:,i] = w'' dq_i + dphi_i E w'
// where dphi_k = sum_{l<k} dq_l is the rate of segment k's base angle.
#pragma once

#include <cmath>

namespace softgrip {
namespace detail {
inline Vec2 perp(const Vec2& v) { return Vec2(v.y(), -v.x()); }  // E v
}  // namespace detail

template <int N>
void computeKinematics(const FingerModelT<N>& model, FingerDataT<N>& data, const Vec<N>& q) {
  const int n = model.n();
  double phi = 0.0;
  Mat2 R = Mat2::Identity();  // rotation(phi)
  Vec2 p = Vec2::Zero();
  for (int i = 0; i < n; ++i) {
    const PccFunctions f = pccFunctions(q[i]);
    const Mat2 RL = model.length[i] * R;
    data.phi_base[i] = phi;
    data.base.col(i) = p;
    data.seg_tip.col(i) = RL * Vec2(f.cosc.v, f.sinc.v);
    data.seg_tip_d1.col(i) = RL * Vec2(f.cosc.d1, f.sinc.d1);
    data.seg_tip_d2.col(i) = RL * Vec2(f.cosc.d2, f.sinc.d2);
    data.seg_com.col(i) = RL * Vec2(f.comx.v, f.comy.v);
    data.seg_com_d1.col(i) = RL * Vec2(f.comx.d1, f.comy.d1);
    data.seg_com_d2.col(i) = RL * Vec2(f.comx.d2, f.comy.d2);
    data.com.col(i) = p + data.seg_com.col(i);
    p += data.seg_tip.col(i);
    phi += q[i];
    R = turned(R, f);
  }
  data.tip = p;
  data.tip_angle = phi;

  data.J_com.setZero();
  for (int j = 0; j < n; ++j) {
    const Vec2 end_j = data.base.col(j) + data.seg_tip.col(j);
    data.J_tip.col(j) = data.seg_tip_d1.col(j) + detail::perp(data.tip - end_j);
    data.J_com.template block<2, 1>(2 * j, j) = data.seg_com_d1.col(j);
    for (int i = j + 1; i < n; ++i)
      data.J_com.template block<2, 1>(2 * i, j) =
          data.seg_tip_d1.col(j) + detail::perp(data.com.col(i) - end_j);
  }
}

template <int N>
void computeKinematicsDerivatives(const FingerModelT<N>& model, FingerDataT<N>& data,
                                  const Vec<N>& dq) {
  using detail::perp;
  const int n = model.n();
  data.dJ_com.setZero();
  // Walk j downwards so that `suffix` = sum_{k>j} (-dphi_k t_k + dq_k E t'_k).
  double dphi_total = dq.sum();
  Vec2 suffix = Vec2::Zero();
  for (int j = n - 1; j >= 0; --j) {
    const double dphi_j = dphi_total - dq[j];  // base-angle rate of segment j
    const Vec2 h_j = data.seg_tip_d2.col(j) * dq[j] + dphi_j * perp(data.seg_tip_d1.col(j));
    data.dJ_tip.col(j) = h_j + suffix;
    suffix += -dphi_j * data.seg_tip.col(j) + dq[j] * perp(data.seg_tip_d1.col(j));
    dphi_total = dphi_j;
  }
  // Centre of mass of segment i: same sums, truncated at i, closed by the com chord.
  for (int i = 0; i < n; ++i) {
    double dphi_i = 0.0;
    for (int l = 0; l < i; ++l) dphi_i += dq[l];
    data.dJ_com.template block<2, 1>(2 * i, i) =
        data.seg_com_d2.col(i) * dq[i] + dphi_i * perp(data.seg_com_d1.col(i));
    Vec2 acc = -dphi_i * data.seg_com.col(i) + dq[i] * perp(data.seg_com_d1.col(i));
    double dphi_k = dphi_i;
    for (int j = i - 1; j >= 0; --j) {
      dphi_k -= dq[j];  // now the base-angle rate of segment j
      data.dJ_com.template block<2, 1>(2 * i, j) =
          data.seg_tip_d2.col(j) * dq[j] + dphi_k * perp(data.seg_tip_d1.col(j)) + acc;
      acc += -dphi_k * data.seg_tip.col(j) + dq[j] * perp(data.seg_tip_d1.col(j));
    }
  }
}

template <int N>
Mat2N<N> kinematicRegressor(const Vec<N>& q) {
  const int n = static_cast<int>(q.size());
  Mat2N<N> Y(2, n);
  Mat2 R = Mat2::Identity();
  for (int i = 0; i < n; ++i) {
    const PccFunctions f = pccFunctions(q[i]);
    Y.col(i) = R * Vec2(f.cosc.v, f.sinc.v);
    R = turned(R, f);
  }
  return Y;
}

template <int N>
void kinematicRegressorInto(const Vec<N>& q, Mat2N<N>& Y) {
  Mat2 R = Mat2::Identity();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const PccFunctions f = pccFunctions(q[i]);
    Y.col(i) = R * Vec2(f.cosc.v, f.sinc.v);
    R = turned(R, f);
  }
}

template <int N>
Vec2 tipFromLengths(const Vec<N>& q, const Vec<N>& L) {
  Vec2 x = Vec2::Zero();
  Mat2 R = Mat2::Identity();
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    const PccFunctions f = pccFunctions(q[j]);
    x += L[j] * (R * Vec2(f.cosc.v, f.sinc.v));
    R = turned(R, f);
  }
  return x;
}

template <int N>
void velocityRegressor(const Vec<N>& q, const Vec<N>& dq, Mat2N<N>& Y) {
  const int n = static_cast<int>(q.size());
  double dphi = 0.0;
  Mat2 R = Mat2::Identity();
  for (int j = 0; j < n; ++j) {
    const PccFunctions f = pccFunctions(q[j]);
    Y.col(j) = dphi * detail::perp(R * Vec2(f.cosc.v, f.sinc.v)) + dq[j] * (R * Vec2(f.cosc.d1, f.sinc.d1));
    R = turned(R, f);
    dphi += dq[j];
  }
}

template <int N>
Vec2 centreLinePoint(const FingerModelT<N>& model, const FingerDataT<N>& data, const Vec<N>& q,
                     int segment, double u) {
  const double qu = q[segment] * u;
  const PccFunctions f = pccFunctions(qu);
  return data.base.col(segment) + model.length[segment] * u *
                                      (rotation(data.phi_base[segment]) * Vec2(f.cosc.v, f.sinc.v));
}

}  // namespace softgrip
