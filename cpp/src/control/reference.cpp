#include "softgrip/control/reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace softgrip {

template <int N>
SinusoidReferenceT<N>::SinusoidReferenceT(const Vec<N>& offset, const Vec<N>& amplitude,
                                          const Vec<N>& omega, const Vec<N>& phase)
    : offset_(offset), amplitude_(amplitude), omega_(omega), phase_(phase) {
  if (amplitude.size() != offset.size() || omega.size() != offset.size() ||
      phase.size() != offset.size())
    throw std::invalid_argument("sinusoid reference: offset, amplitude, omega and phase must "
                                "have the same number of segments");
  if (!offset.allFinite() || !amplitude.allFinite() || !omega.allFinite() || !phase.allFinite())
    throw std::invalid_argument("sinusoid reference: non-finite parameter");
}

template <int N>
void SinusoidReferenceT<N>::evaluate(double t, ReferenceT<N>& out) const {
  for (Eigen::Index i = 0; i < offset_.size(); ++i) {
    const double a = omega_[i] * t + phase_[i];
    const double s = std::sin(a), c = std::cos(a);
    out.q[i] = offset_[i] + amplitude_[i] * s;
    out.dq[i] = amplitude_[i] * omega_[i] * c;
    out.ddq[i] = -amplitude_[i] * omega_[i] * omega_[i] * s;
  }
}

template <int N>
SmoothStepReferenceT<N>::SmoothStepReferenceT(const Vec<N>& q0, const Vec<N>& q1, double t0,
                                              double duration)
    : q0_(q0), q1_(q1), t0_(t0), duration_(duration) {
  if (q0.size() != q1.size())
    throw std::invalid_argument("smooth step reference: q0 and q1 differ in size");
  if (!(duration > 0.0) || !std::isfinite(duration) || !std::isfinite(t0))
    throw std::invalid_argument("smooth step reference: duration must be > 0 and t0 finite");
  if (!q0.allFinite() || !q1.allFinite())
    throw std::invalid_argument("smooth step reference: non-finite q0 or q1");
}

template <int N>
void SmoothStepReferenceT<N>::evaluate(double t, ReferenceT<N>& out) const {
  const double u = std::clamp((t - t0_) / duration_, 0.0, 1.0);
  const double inside = (t > t0_ && t < t0_ + duration_) ? 1.0 : 0.0;
  const double u2 = u * u, u3 = u2 * u;
  const double f = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  const double df = inside * 30.0 * u2 * (1.0 - u) * (1.0 - u) / duration_;
  const double ddf = inside * 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (duration_ * duration_);
  for (Eigen::Index i = 0; i < q0_.size(); ++i) {
    const double dq = q1_[i] - q0_[i];
    out.q[i] = q0_[i] + dq * f;
    out.dq[i] = dq * df;
    out.ddq[i] = dq * ddf;
  }
}

// Natural cubic spline: second derivatives m at the knots solve the tridiagonal system
//   h_{k-1} m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_k m_{k+1} = 6 (d_k - d_{k-1}),  m_0 = m_end = 0
// (Thomas algorithm, once at construction).
template <int N>
SplineReferenceT<N>::SplineReferenceT(const Eigen::VectorXd& t, const Eigen::MatrixXd& q)
    : t_(t), q_(q) {
  const Eigen::Index m = t.size();
  if (m < 2) throw std::invalid_argument("spline reference: need at least 2 samples");
  if (q.rows() != m)
    throw std::invalid_argument("spline reference: " + std::to_string(q.rows()) +
                                " rows of q for " + std::to_string(m) + " sample times");
  if (N != Dynamic && q.cols() != N)
    throw std::invalid_argument("spline reference: q has " + std::to_string(q.cols()) +
                                " columns, expected " + std::to_string(N));
  for (Eigen::Index k = 0; k < m; ++k) {
    if (!std::isfinite(t[k]) || !q.row(k).allFinite())
      throw std::invalid_argument("spline reference: sample " + std::to_string(k) +
                                  " is not finite");
    if (k > 0 && !(t[k] > t[k - 1]))
      throw std::invalid_argument("spline reference: sample " + std::to_string(k) +
                                  ": time " + std::to_string(t[k]) +
                                  " does not increase (previous " + std::to_string(t[k - 1]) + ")");
  }
  m2_ = Eigen::MatrixXd::Zero(m, q.cols());
  if (m < 3) return;
  const Eigen::Index k_in = m - 2;  // interior knots
  Eigen::VectorXd diag(k_in), upper(k_in), rhs(k_in);
  for (Eigen::Index c = 0; c < q.cols(); ++c) {
    for (Eigen::Index k = 1; k <= k_in; ++k) {
      const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
      diag[k - 1] = 2.0 * (h0 + h1);
      upper[k - 1] = h1;
      rhs[k - 1] = 6.0 * ((q(k + 1, c) - q(k, c)) / h1 - (q(k, c) - q(k - 1, c)) / h0);
    }
    // forward sweep (sub-diagonal entry of row k is h_{k-1} = t[k] - t[k-1])
    for (Eigen::Index j = 1; j < k_in; ++j) {
      const double lower = t[j + 1] - t[j];
      const double w = lower / diag[j - 1];
      diag[j] -= w * upper[j - 1];
      rhs[j] -= w * rhs[j - 1];
    }
    m2_(k_in, c) = rhs[k_in - 1] / diag[k_in - 1];
    for (Eigen::Index j = k_in - 2; j >= 0; --j)
      m2_(j + 1, c) = (rhs[j] - upper[j] * m2_(j + 2, c)) / diag[j];
  }
}

template <int N>
void SplineReferenceT<N>::evaluate(double t, ReferenceT<N>& out) const {
  const Eigen::Index m = t_.size();
  if (!(t > t_[0]) || t >= t_[m - 1]) {
    const Eigen::Index k = (t >= t_[m - 1]) ? m - 1 : 0;
    out.q = q_.row(k).transpose();
    out.dq.setZero();
    out.ddq.setZero();
    return;
  }
  const double* begin = t_.data();
  const Eigen::Index k = std::upper_bound(begin, begin + m, t) - begin - 1;  // t_k <= t < t_k+1
  const double h = t_[k + 1] - t_[k];
  const double a = (t_[k + 1] - t) / h, b = (t - t_[k]) / h;
  for (Eigen::Index c = 0; c < q_.cols(); ++c) {
    const double y0 = q_(k, c), y1 = q_(k + 1, c), m0 = m2_(k, c), m1 = m2_(k + 1, c);
    out.q[c] = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    out.dq[c] = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
    out.ddq[c] = a * m0 + b * m1;
  }
}

template class SinusoidReferenceT<2>;
template class SinusoidReferenceT<Dynamic>;
template class SmoothStepReferenceT<2>;
template class SmoothStepReferenceT<Dynamic>;
template class SplineReferenceT<2>;
template class SplineReferenceT<Dynamic>;

}  // namespace softgrip
