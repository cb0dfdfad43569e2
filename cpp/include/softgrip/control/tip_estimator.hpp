// Where the fingertip is *now*, from a camera that is late and slow (the Cartesian
// controllers' tip feedback). A camera sample says where the tip was at its capture time
// t_c, some tens of ms ago. The flex angles are read every period, so the estimator keeps
// the angles of the last `capacity` periods and carries the camera's tip forward by what the
// kinematics predict the angles did since t_c:
//     x_now = x_cam + Y_k(q_now) L_hat - Y_k(q(t_c)) L_hat          (x = Y_k(q) L, chapter 6)
// An error of the kinematic estimate then only enters through the motion since t_c, not
// through the whole position. Without any valid sample yet the estimate is the kinematics
// alone, Y_k(q_now) L_hat; an invalid (lost) sample is skipped and the last valid one is
// carried forward; a sample older than the history is carried from the oldest angles kept.
// The camera's residual r = x_cam - x_capture is the kinematic model's error plus the
// camera's noise; the model's error changes only with the pose, the noise every frame. With
// a residual time constant tau > 0 the estimate is x_now + r_f, r_f a first-order low-pass of
// r over the frames (r_f += (1 - exp(-dt_c / tau)) (r - r_f), dt_c between capture times):
// the frame-to-frame noise is averaged, the tip's motion still comes from the angles at once.
// The loop, not the estimator, decides when a camera is stale enough to be a fault
// (softgrip-rig's tip watchdog). No allocation after construction.
#pragma once

#include <algorithm>
#include <cmath>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/model/kinematics.hpp"

namespace softgrip {

template <int N>
class TipEstimatorT {
 public:
  TipEstimatorT() = default;
  /// n segments, angle history of `capacity` periods (>= 2; 256 covers 250 ms at 1 kHz).
  TipEstimatorT(int n, int capacity = 256)
      : t_(Eigen::VectorXd::Zero(capacity)), q_(Eigen::MatrixXd::Zero(n, capacity)),
        q_cap_(Vec<N>::Zero(n)), interp_(Vec<N>::Zero(n)), Y_cap_(Mat2N<N>::Zero(2, n)) {}

  void reset() {
    samples_ = 0;
    count_ = 0;
    head_ = 0;
    have_camera_ = false;
    fresh_ = false;
    residual_.setZero();
  }

  /// Record this period's angles, take the measurement's tip sample if it is new and valid,
  /// and return the tip estimate [m] for lengths L_hat.
  const Vec2& update(const MeasurementT<N>& m, const Vec<N>& L_hat) {
    return update(m, tipFromLengths<N>(m.q, L_hat), L_hat);
  }
  /// The same when the caller has the kinematic tip Y_k(q_now) L_hat already (no second
  /// kinematics pass: Y_k at the capture angles is computed once per camera sample).
  const Vec2& update(const MeasurementT<N>& m, const Vec2& x_model, const Vec<N>& L_hat) {
    record(m);
    return carry(x_model, Y_cap_ * L_hat);
  }
  /// Record this period's angles and take the measurement's tip sample if it is new and
  /// valid: true when it was (then captureAngles() are its angles).
  bool record(const MeasurementT<N>& m) {
    push(m.t, m.q);
    if (!m.tips[0].valid || (have_camera_ && m.tips[0].seq == seq_ && m.tips[0].t == t_cam_)) return false;
    have_camera_ = true;
    ++samples_;
    seq_ = m.tips[0].seq;
    t_prev_ = samples_ == 1 ? m.tips[0].t : t_cam_;
    t_cam_ = m.tips[0].t;
    fresh_ = true;
    x_cam_ = m.tips[0].x;
    anglesAt(t_cam_ + angle_lag_, q_cap_);
    kinematicRegressorInto<N>(q_cap_, Y_cap_);
    return true;
  }
  /// The estimate from the model's tip now and at the capture angles [m] (any tip model: the
  /// rigid Y_k L_hat, or a deflected one): x_cam + x_now - x_capture, x_now without a camera.
  /// With a residual time constant the residual x_cam - x_capture is taken at each new
  /// sample's first carry and low-passed over the samples.
  const Vec2& carry(const Vec2& x_now, const Vec2& x_capture) {
    if (!have_camera_) {
      x_ = x_now;
    } else if (tau_ <= 0.0) {
      x_ = x_cam_ + x_now - x_capture;
    } else {
      if (fresh_) {
        const Vec2 r = x_cam_ - x_capture;
        const double a = samples_ == 1 ? 1.0 : 1.0 - std::exp(-std::max(0.0, t_cam_ - t_prev_) / tau_);
        residual_ += a * (r - residual_);
        fresh_ = false;
      }
      x_ = x_now + residual_;
    }
    return x_;
  }

  /// [s]: the angles read at t describe the finger at t - lag (the flex chain's delay), so a
  /// sample captured at t_c is matched to the angles read at t_c + lag (default 0).
  void setAngleLag(double lag) { angle_lag_ = lag; }
  /// [s] the residual's time constant tau (0: each sample's residual as it is).
  void setResidualTime(double tau) { tau_ = tau; }
  /// The low-passed residual r_f [m] (tau > 0; 0 before a camera sample).
  const Vec2& residual() const { return residual_; }
  const Vec2& tip() const { return x_; }
  bool hasCamera() const { return have_camera_; }
  long samples() const { return samples_; }  ///< valid camera samples taken since reset
  double cameraTime() const { return t_cam_; }  ///< capture time of the sample in use [s]
  const Vec2& cameraTip() const { return x_cam_; }  ///< that sample's tip [m]
  const Vec<N>& captureAngles() const { return q_cap_; }  ///< the angles at its capture [rad]
  const Mat2N<N>& captureRegressor() const { return Y_cap_; }  ///< Y_k at those angles

 private:
  void push(double t, const Vec<N>& q) {
    const Eigen::Index cap = t_.size();
    const Eigen::Index i = (head_ + count_) % cap;
    t_[i] = t;
    q_.col(i) = q;
    if (count_ < cap) ++count_; else head_ = (head_ + 1) % cap;
  }
  // Angles at time tc, linearly interpolated between the recorded periods (clamped to the
  // oldest and newest kept).
  void anglesAt(double tc, Vec<N>& out) {
    const Eigen::Index cap = t_.size();
    auto at = [&](Eigen::Index k) { return (head_ + k) % cap; };
    Eigen::Index hi = count_ - 1;
    if (tc >= t_[at(hi)]) { out = q_.col(at(hi)); return; }
    if (tc <= t_[at(0)]) { out = q_.col(at(0)); return; }
    while (hi > 0 && t_[at(hi - 1)] > tc) --hi;
    const Eigen::Index a = at(hi - 1), b = at(hi);
    const double u = (tc - t_[a]) / (t_[b] - t_[a]);
    interp_ = (1.0 - u) * q_.col(a) + u * q_.col(b);
    out = interp_;
  }

  Eigen::VectorXd t_;
  Eigen::MatrixXd q_;
  Eigen::Index head_ = 0, count_ = 0;
  bool have_camera_ = false, fresh_ = false;
  long samples_ = 0;
  std::uint32_t seq_ = 0;
  double t_cam_ = 0.0, t_prev_ = 0.0, angle_lag_ = 0.0, tau_ = 0.0;
  Vec2 x_cam_ = Vec2::Zero(), x_ = Vec2::Zero(), residual_ = Vec2::Zero();
  Vec<N> q_cap_, interp_;
  Mat2N<N> Y_cap_;
};

}  // namespace softgrip
