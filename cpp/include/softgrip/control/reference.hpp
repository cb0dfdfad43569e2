// Reference generators for bending-angle control: q_d(t) with analytic first and second
// derivatives (the adaptive-sliding law needs ddq_d, eq. 4-3 differentiated).
//   SinusoidReference:   q_d = offset + amplitude sin(omega t + phase)  (thesis chapter 5)
//   SmoothStepReference: quintic (minimum-jerk) transition from q0 to q1, C2 in time
//   SplineReference:     natural cubic spline through samples (t_k, q_k), e.g. from a file
// Every generator evaluates into a caller-owned ReferenceT without allocating.
#pragma once

#include <vector>

#include "softgrip/control/controller.hpp"

namespace softgrip {

template <int N>
class ReferenceGeneratorT {
 public:
  virtual ~ReferenceGeneratorT() = default;
  /// q_d, dq_d, ddq_d at time t [s] into out (sized n by the caller: see make()).
  virtual void evaluate(double t, ReferenceT<N>& out) const = 0;
  virtual int n() const = 0;
  /// A reference sized for this generator (allocates for Dynamic: call once, reuse).
  ReferenceT<N> make() const {
    ReferenceT<N> r{Vec<N>::Zero(n()), Vec<N>::Zero(n()), Vec<N>::Zero(n())};
    return r;
  }
  ReferenceT<N> at(double t) const {
    ReferenceT<N> r = make();
    evaluate(t, r);
    return r;
  }
};

/// Per segment: q = offset + amplitude sin(omega t + phase); [rad], [rad], [rad/s], [rad].
template <int N>
class SinusoidReferenceT final : public ReferenceGeneratorT<N> {
 public:
  /// @throw std::invalid_argument when the vectors differ in size or are not finite.
  SinusoidReferenceT(const Vec<N>& offset, const Vec<N>& amplitude, const Vec<N>& omega,
                     const Vec<N>& phase);
  void evaluate(double t, ReferenceT<N>& out) const override;
  int n() const override { return int(offset_.size()); }

 private:
  Vec<N> offset_, amplitude_, omega_, phase_;
};

/// Per segment: q0 before t0, q1 after t0 + duration, the quintic 10u^3 - 15u^4 + 6u^5 between
/// (u = (t - t0)/duration): zero rate and acceleration at both ends.
template <int N>
class SmoothStepReferenceT final : public ReferenceGeneratorT<N> {
 public:
  /// duration [s] > 0. @throw std::invalid_argument otherwise.
  SmoothStepReferenceT(const Vec<N>& q0, const Vec<N>& q1, double t0, double duration);
  void evaluate(double t, ReferenceT<N>& out) const override;
  int n() const override { return int(q0_.size()); }

 private:
  Vec<N> q0_, q1_;
  double t0_, duration_;
};

/// Natural cubic spline through (t_k, q_k), k = 0..m-1, m >= 2, t strictly increasing.
/// Outside [t_0, t_{m-1}] it holds the end value with zero rate (a reference that stops).
template <int N>
class SplineReferenceT final : public ReferenceGeneratorT<N> {
 public:
  /// t: m sample times [s]; q: m x n samples [rad].
  /// @throw std::invalid_argument naming the first bad sample (row) or a shape mismatch.
  SplineReferenceT(const Eigen::VectorXd& t, const Eigen::MatrixXd& q);
  void evaluate(double t, ReferenceT<N>& out) const override;
  int n() const override { return int(q_.cols()); }
  double startTime() const { return t_[0]; }
  double endTime() const { return t_[t_.size() - 1]; }

 private:
  Eigen::VectorXd t_;
  Eigen::MatrixXd q_, m2_;  ///< samples and second derivatives at the knots, m x n
};

using SinusoidReference2 = SinusoidReferenceT<2>;
using SmoothStepReference2 = SmoothStepReferenceT<2>;
using SplineReference2 = SplineReferenceT<2>;
using ReferenceGenerator2 = ReferenceGeneratorT<2>;

extern template class SinusoidReferenceT<2>;
extern template class SinusoidReferenceT<Dynamic>;
extern template class SmoothStepReferenceT<2>;
extern template class SmoothStepReferenceT<Dynamic>;
extern template class SplineReferenceT<2>;
extern template class SplineReferenceT<Dynamic>;

}  // namespace softgrip
