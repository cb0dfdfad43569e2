// The fingertip's lengths and the load on it, from the camera (the Cartesian adaptive
// controller's kinematic and force channels kept apart; docs/control.md, "Load rejection").
//
// A tip force f bends a compliant finger at its base and at the junction (thesis 6.1,
// `softgrip identify-compliance`): the camera sees
//     x_cam = w(q, L, f) = R(b0) (e1 + R(b1) (tip - e1)),   tip = Y_k(q) L,  e1 = Y_k(q)_0 L_0,
//     b0 = c0 (moment of f about the base),  b1 = c1 (moment of f about the junction)
// (the flex sensors measure the PCC angles q, not b). At one pose a 2-D camera tip cannot
// tell four unknowns (L, f) apart, and a gradient law on the lengths alone fits a deflection
// as wrong lengths (what the length estimates did under a load before). This observer is a
// Kalman filter on z = (L, f) that says how each changes: the lengths are constant (a small
// random walk keeps them alive), the force is piecewise constant: a slow random walk, and a
// jump of `force_jump` standard deviation when `jump_confirm` samples in a row have a
// normalised innovation nu^T S^-1 nu above `jump_gate` (a load coming on or off moves the tip
// within one frame by more than the camera's noise; the lengths' covariance is by then far
// smaller, so the jump goes to f). A lone sample above the gate is an outlier and skipped.
// The measurement variance is the camera's plus timing_noise^2 v v^T: a tip moving at v is
// mispredicted by v times any error in matching the sample to its angles.
// While the path moves, Y_k(q) and the compliance C(q) = dw/df change differently, which is
// what separates L from a slowly varying f. Measurement model: w exactly (a fixed point on
// the deflected geometry, as the plant's balance); its Jacobian: H = [dw/dL at the held
// deflection, C(q)] (the first-order compliance c0 u0 u0^T + c1 u1 u1^T, u = (r_y, -r_x)).
// No allocation after construction; one update per new camera sample.
#pragma once

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "softgrip/model/kinematics.hpp"

namespace softgrip {

/// Noise model and compliance of TipLoadObserverT (SI).
struct TipLoadObserverSettings {
  Vec2 compliance = Vec2::Zero();  ///< base, junction [rad/(N m)] (0: the force is not seen)
  double camera_noise = 2e-4;      ///< [m] std per axis of a camera tip
  double length_prior = 0.3;       ///< std of L_hat(0), relative to L_hat(0)
  double length_walk = 1e-5;       ///< [m/sqrt(s)] random walk of the lengths
  double force_prior = 0.02;       ///< [N] std of f_hat(0) = 0
  double force_walk = 1e-4;        ///< [N/sqrt(s)] slow drift of the force (in effect constant between jumps)
  double force_jump = 0.5;         ///< [N] std added to the force on a jump
  double jump_gate = 12.0;         ///< NIS above which a sample may be a jump of the force
  /// Consecutive samples above the gate that make a jump (a lone one is an outlier: skipped).
  int jump_confirm = 2;
  /// [s] std of the sample's timing against the angles (sensor-chain lag, capture jitter): the
  /// measurement variance gains timing_noise^2 v v^T for a tip moving at v.
  double timing_noise = 0.005;
  double force_limit = 1.0;        ///< |f_hat_x|, |f_hat_y| <= force_limit [N]
};

/// Deflected tip w [m] of a PCC tip and junction e1 under force f for compliance c; beta
/// (b0, b1) [rad] is both the start of the fixed point and its result.
inline Vec2 deflectTip(const Vec2& tip, const Vec2& e1, const Vec2& c, const Vec2& f, Vec2& beta) {
  auto moment = [&](const Vec2& r) { return r.y() * f.x() - r.x() * f.y(); };
  // Contraction ~ c |r| |f| ~ 0.05 at chapter 6's loads; warm-started from the last call's
  // beta (the angles moved little since), so it usually stops after two or three passes.
  for (int it = 0; it < 12; ++it) {
    const Mat2 R0 = rotation(beta[0]);
    const Vec2 jw = R0 * e1;
    const Vec2 w = jw + R0 * rotation(beta[1]) * (tip - e1);
    const Vec2 next(c[0] * moment(w), c[1] * moment(w - jw));
    const double change = (next - beta).cwiseAbs().maxCoeff();
    beta = next;
    if (change < 1e-13) break;
  }
  const Mat2 R0 = rotation(beta[0]);
  return R0 * e1 + R0 * rotation(beta[1]) * (tip - e1);
}

template <int N>
class TipLoadObserverT {
 public:
  static constexpr int Z = N == Dynamic ? Dynamic : N + 2;
  using ZVec = Eigen::Matrix<double, Z, 1>;
  using ZMat = Eigen::Matrix<double, Z, Z>;
  using HMat = Eigen::Matrix<double, 2, Z>;
  using KMat = Eigen::Matrix<double, Z, 2>;

  TipLoadObserverT() = default;
  /// @throw std::invalid_argument on a negative, non-finite or zero-noise setting.
  TipLoadObserverT(int n, const TipLoadObserverSettings& s) : s_(s), n_(n) {
    auto check = [](double v, bool positive, const char* what) {
      if (!std::isfinite(v) || v < 0.0 || (positive && v == 0.0))
        throw std::invalid_argument(std::string("tip load observer ") + what +
                                    (positive ? ": expected a finite value > 0" : ": expected a finite value >= 0"));
    };
    check(s.compliance[0], false, "compliance (base)");
    check(s.compliance[1], false, "compliance (junction)");
    check(s.camera_noise, true, "camera_noise");
    check(s.length_prior, true, "length_prior");
    check(s.length_walk, false, "length_walk");
    check(s.force_prior, true, "force_prior");
    check(s.force_walk, false, "force_walk");
    check(s.force_jump, false, "force_jump");
    check(s.jump_gate, true, "jump_gate");
    check(s.force_limit, false, "force_limit");
    check(s.timing_noise, false, "timing_noise");
    if (s.jump_confirm < 1) throw std::invalid_argument("tip load observer jump_confirm: expected >= 1");
    z_ = ZVec::Zero(n + 2);
    P_ = ZMat::Zero(n + 2, n + 2);
    H_ = HMat::Zero(2, n + 2);
    K_ = PHt_ = KMat::Zero(n + 2, 2);
    T_ = ZMat::Zero(n + 2, n + 2);
    IKH_ = ZMat::Zero(n + 2, n + 2);
    Y_ = Mat2N<N>::Zero(2, n);
    L_ = L_min_ = L_max_ = Vec<N>::Zero(n);
  }

  /// Start from lengths L0 [m] (std length_prior L0) and no force; L_hat is kept in [L_min, L_max].
  void reset(const Vec<N>& L0, const Vec<N>& L_min, const Vec<N>& L_max) {
    z_.head(n_) = L0;
    z_.tail(2).setZero();
    P_.setZero();
    for (int i = 0; i < n_; ++i) P_(i, i) = std::pow(s_.length_prior * L0[i], 2);
    P_(n_, n_) = P_(n_ + 1, n_ + 1) = s_.force_prior * s_.force_prior;
    L_min_ = L_min;
    L_max_ = L_max;
    L_ = L0;
    f_.setZero();
    beta_.setZero();
    started_ = false;
    jumps_ = 0;
    above_ = 0;
    nis_ = 0.0;
  }

  /// One camera sample: tip x_cam [m] captured at time t_c [s] at angles q_c [rad], the tip
  /// moving at v [m/s] then. A sample above the gate waits for jump_confirm - 1 more.
  void update(const Vec<N>& q_c, const Vec2& x_cam, double t_c, const Vec2& v = Vec2::Zero()) {
    const double dt = started_ ? std::max(0.0, t_c - t_last_) : 0.0;
    started_ = true;
    t_last_ = t_c;
    for (int i = 0; i < n_; ++i) P_(i, i) += s_.length_walk * s_.length_walk * dt;
    const double qf = s_.force_walk * s_.force_walk * dt;
    P_(n_, n_) += qf;
    P_(n_ + 1, n_ + 1) += qf;
    const Vec2 nu = x_cam - measure(q_c);
    R_ = s_.camera_noise * s_.camera_noise * Mat2::Identity();
    R_.noalias() += s_.timing_noise * s_.timing_noise * v * v.transpose();
    Mat2 S = innovationCovariance();
    nis_ = nu.dot(S.inverse() * nu);
    above_ = nis_ > s_.jump_gate ? above_ + 1 : 0;
    if (above_ > 0 && above_ < s_.jump_confirm) return;  // an outlier until confirmed
    if (above_ >= s_.jump_confirm && s_.force_jump > 0.0) {
      ++jumps_;
      above_ = 0;
      P_(n_, n_) += s_.force_jump * s_.force_jump;
      P_(n_ + 1, n_ + 1) += s_.force_jump * s_.force_jump;
      S = innovationCovariance();
    }
    PHt_.noalias() = P_ * H_.transpose();
    K_.noalias() = PHt_ * S.inverse();
    z_.noalias() += K_ * nu;
    // Joseph form: stays symmetric and positive definite in floating point.
    IKH_.setIdentity();
    IKH_.noalias() -= K_ * H_;
    T_.noalias() = IKH_ * P_;
    P_.noalias() = T_ * IKH_.transpose();
    PHt_.noalias() = K_ * R_;  // (the buffer is free again: no temporary for dynamic sizes)
    P_.noalias() += PHt_ * K_.transpose();
    z_.head(n_) = z_.head(n_).cwiseMax(L_min_).cwiseMin(L_max_);
    z_.tail(2) = z_.tail(2).cwiseMax(-s_.force_limit).cwiseMin(s_.force_limit);
    L_ = z_.head(n_);
    f_ = z_.tail(2);
  }

  /// The tip the camera would see at angles q with the current estimates [m].
  Vec2 predict(const Vec<N>& q) {
    kinematicRegressorInto<N>(q, Y_);
    const Vec2 tip = Y_ * L_, e1 = n_ >= 2 ? Vec2(Y_.col(0) * L_[0]) : Vec2::Zero();
    return deflectTip(tip, e1, s_.compliance, f_, beta_);
  }
  /// The same from the PCC tip and junction the caller has (no kinematics pass).
  Vec2 deflect(const Vec2& tip, const Vec2& e1) { return deflectTip(tip, e1, s_.compliance, f_, beta_); }

  const Vec<N>& lengths() const { return L_; }       ///< L_hat [m]
  const Vec2& force() const { return f_; }           ///< f_hat [N], base frame
  double lengthStd(int i) const { return std::sqrt(P_(i, i)); }
  const ZMat& covariance() const { return P_; }      ///< of (L_hat, f_hat)
  int jumps() const { return jumps_; }               ///< samples taken as a jump of the force
  double nis() const { return nis_; }                ///< the last sample's nu^T S^-1 nu
  const TipLoadObserverSettings& settings() const { return s_; }

 private:
  Mat2 innovationCovariance() {
    PHt_.noalias() = P_ * H_.transpose();
    Mat2 S;
    S.noalias() = H_ * PHt_;
    return S + R_;
  }
  // w(q_c) with the prior estimates, and H = dw/dz there.
  Vec2 measure(const Vec<N>& q) {
    kinematicRegressorInto<N>(q, Y_);
    const Vec2 tip = Y_ * L_;
    const Vec2 e1 = n_ >= 2 ? Vec2(Y_.col(0) * L_[0]) : Vec2::Zero();
    const Vec2 w = deflectTip(tip, e1, s_.compliance, f_, beta_);
    const Mat2 R0 = rotation(beta_[0]), R01 = R0 * rotation(beta_[1]);
    for (int i = 0; i < n_; ++i) H_.col(i) = (i == 0 ? R0 : R01) * Y_.col(i);
    const Vec2 jw = R0 * e1;
    const Vec2 u0(w.y(), -w.x()), u1(w.y() - jw.y(), jw.x() - w.x());
    H_.template rightCols<2>() = s_.compliance[0] * u0 * u0.transpose() + s_.compliance[1] * u1 * u1.transpose();
    return w;
  }

  TipLoadObserverSettings s_;
  int n_ = 0;
  ZVec z_;
  ZMat P_, IKH_, T_;
  HMat H_;
  KMat K_, PHt_;
  Mat2N<N> Y_;
  Vec<N> L_, L_min_, L_max_;
  Vec2 f_ = Vec2::Zero(), beta_ = Vec2::Zero();
  bool started_ = false;
  double t_last_ = 0.0, nis_ = 0.0;
  Mat2 R_ = Mat2::Zero();
  int jumps_ = 0, above_ = 0;
};

}  // namespace softgrip
