#include "softgrip/plant/virtual_rig.hpp"

#include "softgrip/core/lowpass.hpp"
#include "softgrip/core/pressure_limits.hpp"
#include "softgrip/model/ros2.hpp"

#include <algorithm>
#include <cmath>
#include <Eigen/LU>
#include <limits>
#include <sstream>

namespace softgrip {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): spreads a small seed over 64 bits, so that
// consecutive seeds start the Mersenne Twister in unrelated states.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw InvalidRigConfig(key, "VirtualRigConfig: " + key + " " + what);
}

// A face (obstacle, load cell) needs a direction to push along.
void requireDirection(const std::string& key, const Vec2& normal) {
  if (!(normal.allFinite() && normal.norm() > 1e-12)) bad(key, "must be a finite non-zero vector");
}

}  // namespace

bool VirtualRigConfig::hasSensorErrors() const {
  auto differs = [](const std::vector<double>& v, double ideal) {
    return std::any_of(v.begin(), v.end(), [&](double x) { return x != ideal; });
  };
  return differs(flex_offset, 0.0) || differs(flex_scale, 1.0) || differs(flex_hysteresis, 0.0) ||
         differs(flex_drift, 0.0) || differs(pressure_offset, 0.0);
}

// The bounds of every key come from the settings table (virtualRigSettings()); what is left
// here are the rules that tie keys together.
void VirtualRigConfig::validate() const {
  if (const auto v = settings::firstViolation(virtualRigSettings(), *this))
    throw InvalidRigConfig(v->first, "VirtualRigConfig: " + v->first + " = " + v->second);
  if (time_constant.empty()) bad("time_constant", "needs at least one entry [s]");
  if (load_cell.enabled) requireDirection("load_cell.normal", load_cell.normal);
  if (camera.enabled) {
    if (camera.rate > sample_rate) bad("camera.rate", "must not exceed sample_rate");
    if (camera.dropout_end < camera.dropout_start)
      bad("camera.dropout_start/end", "must satisfy dropout_start <= dropout_end");
  }
  if (obstacle.enabled) requireDirection("obstacle.normal", obstacle.normal);
  if (force.enabled) {
    if (force.times.empty()) {
      if (force.end < force.start) bad("force.start/end", "must satisfy start <= end (start finite)");
    } else {
      if (force.forces.size() != force.times.size())
        bad("force.forces", "needs one force per entry of force.times");
      for (size_t i = 1; i < force.times.size(); ++i)
        if (!(force.times[i] > force.times[i - 1]))
          bad("force.times[" + std::to_string(i) + "]", "must be finite and strictly increasing");
    }
  }
}

template <int N>
VirtualRigT<N>::VirtualRigT(const FingerModelT<N>& truth, const VirtualRigConfig& cfg)
    : truth_(truth), cfg_(cfg), data_(truth), rk4_(truth.n()), ros2_(truth.n()) {
  truth_.validate();
  cfg_.validate();
  const int n = truth_.n();
  x_.q.setZero(n);
  x_.dq.setZero(n);
  for (auto* v : {&p_, &p_mid_, &p_cmd_, &tau_, &valve_gain_, &play_, &flex_override_, &p_override_}) v->setZero(n);
  sensor_errors_ = cfg_.hasSensorErrors();
  flex_state_.setZero(cfg_.flex_order, n);
  // Delay line of true angles: q(t_k - d) needs samples k - m and k - m - 1, m = floor(d / T).
  delay_samples_ = cfg_.flex_delay * cfg_.sample_rate;
  delay_line_.setZero(static_cast<Eigen::Index>(std::floor(delay_samples_)) + 2, n);
  has_flex_override_.setConstant(n, false);
  has_p_override_.setConstant(n, false);
  meas_.q.setZero(n);
  meas_.p.setZero(n);
  for (int i = 0; i < n; ++i) tau_[i] = cfg_.timeConstant(i);
  if (cfg_.junction_compliance > 0.0 && n < 2)
    throw InvalidRigConfig("VirtualRigConfig: junction_compliance needs at least 2 segments");
  const ObstacleConfig& ob = cfg_.obstacle;
  if (ob.enabled) obstacle_ = Face{true, ob.point, ob.normal.normalized(), ob.stiffness, ob.damping};
  const LoadCellConfig& lc = cfg_.load_cell;
  if (lc.enabled) cell_ = Face{true, lc.point, lc.normal.normalized(), lc.stiffness, lc.damping};
  if (cfg_.camera.enabled)
    camera_queue_.resize(static_cast<std::size_t>(std::ceil(cfg_.camera.latency * cfg_.camera.rate)) + 2);
  substeps_ = cfg_.substeps;
  if (substeps_ == 0) {
    const double k = obstacle_.stiffness + cell_.stiffness;
    const double c = obstacle_.damping + cell_.damping;
    substeps_ = cfg_.integrator == Method::Rk4
                    ? rk4Substeps(truth_, Vec<N>::Zero(n).eval(), cfg_.period(), k, c)
                    : ros2Substeps(cfg_.period(), kRos2MaxStepContact);
  }
  reset(Vec<N>::Zero(n));
}

template <int N>
void VirtualRigT<N>::reset(const Vec<N>& q0) {
  reset(q0, Vec<N>::Zero(truth_.n()));
}

template <int N>
void VirtualRigT<N>::reset(const Vec<N>& q0, const Vec<N>& p0) {
  if (p0.size() != truth_.n())
    throw std::invalid_argument("VirtualRig::reset: p0 needs n entries [bar]");
  if (q0.size() != truth_.n() || !q0.allFinite())
    throw std::invalid_argument("VirtualRig::reset: q0 needs n finite entries [rad]");
  x_.q = q0;
  x_.dq.setZero();
  setCommand(p0);
  p_ = p_cmd_;
  for (Eigen::Index j = 0; j < flex_state_.rows(); ++j) flex_state_.row(j) = q0.transpose();
  for (Eigen::Index j = 0; j < delay_line_.rows(); ++j) delay_line_.row(j) = q0.transpose();
  play_ = q0;  // the backlash settled on the rest angle, like the filters
  t_ = 0.0;
  beta_ = beta1_ = 0.0;
  f_tip_.setZero();
  f_field_.setZero();
  f_cell_ = cell_reading_ = 0.0;
  step_count_ = 0;
  meas_.tips[0] = TipSample{};
  camera_head_ = camera_count_ = 0;
  camera_frame_ = 0;
  const std::uint64_t a = splitmix64(cfg_.seed), b = splitmix64(a);
  std::seed_seq seq{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32),
                    static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b >> 32)};
  rng_.seed(seq);
  gauss_.reset();
  // The camera's own generator (a different stream of the same seed): turning the camera on
  // leaves the flex and pressure noise of a seed unchanged.
  const std::uint64_t c = splitmix64(b ^ 0x63616d657261ULL);  // "camera"
  std::seed_seq cseq{static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(c >> 32)};
  camera_rng_.seed(cseq);
  uniform_.reset();
  camera_gauss_.reset();
  sample();
}

template <int N>
void VirtualRigT<N>::setCommand(const Vec<N>& p_cmd) {
  for (int i = 0; i < truth_.n(); ++i) {
    const double c = p_cmd[i];
    // A non-finite command vents the chamber (what the valve driver does with garbage).
    p_cmd_[i] = clampPressure(c, cfg_.p_max);
  }
}

// Exact step of the first-order lag over h, then the valve's slew limit and saturation.
template <int N>
void VirtualRigT<N>::updatePressure(double h) {
  const double max_dp = cfg_.rate_limit * h;
  if (h != valve_h_) {  // the valves' step factors, kept while the sub-step stays the same
    for (int i = 0; i < truth_.n(); ++i) valve_gain_[i] = tau_[i] > 0.0 ? -std::expm1(-h / tau_[i]) : 1.0;
    valve_h_ = h;
  }
  for (int i = 0; i < truth_.n(); ++i) {
    const double gain = valve_gain_[i];
    const double dp = std::clamp(gain * (p_cmd_[i] - p_[i]), -max_dp, max_dp);
    p_[i] = std::clamp(p_[i] + dp, 0.0, cfg_.p_max);
  }
}

template <int N>
Vec2 VirtualRigT<N>::externalForce(double t) const {
  const ForceProfileConfig& f = cfg_.force;
  if (!f.enabled) return Vec2::Zero();
  if (f.times.empty()) return (t >= f.start && t < f.end) ? f.force : Vec2::Zero();
  if (t < f.times.front() || t > f.times.back()) return Vec2::Zero();
  const auto it = std::upper_bound(f.times.begin(), f.times.end(), t);
  if (it == f.times.end()) return f.forces.back();
  const size_t k = static_cast<size_t>(it - f.times.begin());
  const double u = (t - f.times[k - 1]) / (f.times[k] - f.times[k - 1]);
  return (1.0 - u) * f.forces[k - 1] + u * f.forces[k];
}

template <int N>
Vec2 VirtualRigT<N>::junction() const {
  return truth_.n() >= 2 ? Vec2(data_.base.col(1)) : Vec2::Zero();
}

// Base deflection turns the whole finger about the origin; the junction deflection turns
// segment 2 onwards about the end of segment 1: w = R(b0) (e1 + R(b1) (tip - e1)).
template <int N>
Vec2 VirtualRigT<N>::deflect(const Vec2& tip_pcc, const Vec2& e1) const {
  if (beta_ == 0.0 && beta1_ == 0.0) return tip_pcc;
  return rotation(beta_) * (e1 + rotation(beta1_) * (tip_pcc - e1));
}

// Quasi-static compliance (chapter 6): beta_j = c_j * (moment of the tip force about joint j)
// on the deflected geometry at the end of each sub-step. The force itself depends on beta when
// the tip presses a stiff face (a 2000 N/m load cell turns the plain fixed-point iteration
// beta <- c M(beta) into one with gain c k r^2 ~ 70: it chatters), so beta solves
// g(beta) = beta - c .* M(beta, F(beta)) = 0 by Newton's method, F the static part of the tip
// force (external + k * depth of every face; the faces' damping acts in the integrator),
// started from the last sub-step's beta. With no face in contact F is the external force and
// the solve converges in one or two steps.
template <int N>
void VirtualRigT<N>::updateDeflection(const Vec2& f_ext) {
  if (cfg_.base_compliance <= 0.0 && cfg_.junction_compliance <= 0.0) return;
  computeKinematics(truth_, data_, x_.q);
  const Vec2 e1 = junction(), tip = data_.tip;
  const Vec2 c(cfg_.base_compliance, cfg_.junction_compliance);
  auto residual = [&](const Vec2& b) -> Vec2 {
    const Mat2 R0 = rotation(b[0]);
    const Vec2 jw = R0 * e1, tw = jw + R0 * rotation(b[1]) * (tip - e1);
    Vec2 f = f_ext;
    for (const Face* face : {&obstacle_, &cell_})
      if (face->enabled) f += face->stiffness * std::max(0.0, face->depth(tw)) * face->normal;
    auto moment = [&](const Vec2& r) { return r.y() * f.x() - r.x() * f.y(); };
    return b - c.cwiseProduct(Vec2(moment(tw), moment(tw - jw)));
  };
  Vec2 b(beta_, beta1_);
  for (int it = 0; it < 8; ++it) {
    const Vec2 g = residual(b);
    if (g.norm() < 1e-13) break;
    Mat2 A;  // dg/dbeta by central differences (a face's kink is where Newton needs care)
    const double h = 1e-7;
    for (int j = 0; j < 2; ++j) {
      Vec2 d = Vec2::Zero();
      d[j] = h;
      A.col(j) = (residual(b + d) - residual(b - d)) / (2.0 * h);
    }
    Vec2 step = A.fullPivLu().solve(g);
    if (!step.allFinite()) break;
    const double cap = 0.05;  // [rad] per iteration: stay in the basin across a face's kink
    if (step.norm() > cap) step *= cap / step.norm();
    b -= step;
  }
  beta_ = b[0];
  beta1_ = b[1];
}

template <int N>
void VirtualRigT<N>::advance() {
  for (int s = 0; s < substeps_; ++s) subStep(s, nullptr);
  endPeriod();
}

template <int N>
void VirtualRigT<N>::subStep(int s, const TipForceField* field) {
  const double T = cfg_.period();
  const double h = T / substeps_;
  const bool junction_on = cfg_.junction_compliance > 0.0;
  const double ts = t_ + s * h;
  p_mid_ = p_;
  updatePressure(h);
  p_mid_ = 0.5 * (p_mid_ + p_);  // mean chamber pressure over the sub-step (2nd order)
  const Vec2 f_ext = externalForce(ts);
  // The deflections of the sub-step's start, held over it. The tip's frame is turned by
  // b0 + b1; the force's generalised torques use the PCC Jacobian in that frame, which for
  // segment 1's share is off by the junction angle b1 (an O(b1) approximation: b1 is a few
  // hundredths of a rad at the chapter-6 loads; docs/virtual_rig.md).
  if (junction_on) computeKinematics(truth_, data_, x_.q);
  const Vec2 e1 = junction_on ? junction() : Vec2::Zero();
  const Mat2 Rt = rotation(beta_ + beta1_);
  auto force = [&](const Vec2& tip, const Vec2& v) -> Vec2 {
    const Vec2 tw = deflect(tip, e1), vw = Rt * v;
    const double fo = obstacle_.force(tw, vw), fc = cell_.force(tw, vw);
    f_cell_ = fc;
    f_tip_ = f_ext + fo * obstacle_.normal + fc * cell_.normal;
    if (field) {  // only then: adding a zero would still be exact, but keep the no-field path as it was
      f_field_ = field->force(tw, vw);
      f_tip_ += f_field_;
    }
    return Rt.transpose() * f_tip_;
  };
  if (cfg_.integrator == Method::Rk4) {
    rk4_.stepWithForce(truth_, data_, x_, p_mid_, force, h);
  } else {
    // While in contact the faces' stiffness k n n^T and damping c n n^T (turned into the
    // PCC frame) enter ROS2's W matrix: the stiff contact then stays stable at 1 ms steps.
    // So do the field's own stiffness and damping.
    Mat2 k_tip = Mat2::Zero(), c_tip = Mat2::Zero();
    if (obstacle_.enabled || cell_.enabled || field) {
      computeKinematics(truth_, data_, x_.q);
      const Vec2 tw = deflect(data_.tip, e1);
      for (const Face* f : {&obstacle_, &cell_}) {
        if (!f->enabled || f->depth(tw) <= 0.0) continue;
        const Vec2 n_pcc = Rt.transpose() * f->normal;
        const Mat2 nn = n_pcc * n_pcc.transpose();
        k_tip += f->stiffness * nn;
        c_tip += f->damping * nn;
      }
      if (field) {
        Mat2 kf, cf;
        field->jacobians(tw, kf, cf);
        k_tip += Rt.transpose() * kf * Rt;
        c_tip += Rt.transpose() * cf * Rt;
      }
    }
    ros2_.stepWithForce(truth_, data_, x_, p_mid_, force, h, k_tip, c_tip);
  }
  // The field's force is held in the deflection balance (not re-evaluated with beta).
  updateDeflection(field ? Vec2(f_ext + f_field_) : f_ext);
}

template <int N>
void VirtualRigT<N>::endPeriod() {
  ++step_count_;
  // k / rate, not k * (1 / rate): no drift from summing periods, and the correctly rounded
  // time, as the rig loop computes it from microsecond stamps (bit-identical runs)
  t_ = static_cast<double>(step_count_) / cfg_.sample_rate;
  sample();
}

template <int N>
void VirtualRigT<N>::sample() {
  const int n = truth_.n();
  const double a = lowPassCoefficient(cfg_.flex_cutoff, cfg_.period());
  // The delay line holds the true angles of the last rows() samples; row (k mod rows) is k.
  const Eigen::Index rows = delay_line_.rows();
  delay_line_.row(step_count_ % rows) = x_.q.transpose();
  const long long m = static_cast<long long>(std::floor(delay_samples_));
  const double frac = delay_samples_ - static_cast<double>(m);
  // Before the first sample the finger rested at q0 (reset filled the line with it).
  auto past = [&](long long j, int i) { return delay_line_(std::max(j, 0LL) % rows, i); };
  meas_.t = t_;
  for (int i = 0; i < n; ++i) {
    const double seen = (1.0 - frac) * past(step_count_ - m, i) + frac * past(step_count_ - m - 1, i);
    double x = (sensor_errors_ ? flexSensor(i, seen) : seen) + cfg_.flex_noise * gauss_(rng_);
    // Identical first-order sections in cascade, each discretised exactly (step invariant);
    // settled at reset: the filters start on the first reading.
    for (Eigen::Index j = 0; j < flex_state_.rows(); ++j) {
      double& y = flex_state_(j, i);
      y = step_count_ == 0 ? x : lowPassStep(y, x, a);
      x = y;
    }
    double y = x;
    if (cfg_.flex_quantum > 0.0) y = cfg_.flex_quantum * std::round(y / cfg_.flex_quantum);
    meas_.q[i] = has_flex_override_[i] ? flex_override_[i] : y;
    const double p_seen = sensor_errors_ ? p_[i] + VirtualRigConfig::segmentValue(cfg_.pressure_offset, i, 0.0) : p_[i];
    const double pm = p_seen + cfg_.pressure_noise * gauss_(rng_);
    meas_.p[i] = has_p_override_[i] ? p_override_[i] : pm;
  }
  if (cell_.enabled) cell_reading_ = f_cell_ + cfg_.load_cell.noise * gauss_(rng_);
  if (cfg_.camera.enabled) sampleCamera();
}

// The backlash (play operator) of width h: its output y stays while the angle is within h/2
// of it and is dragged along otherwise, so a reading approached from below lags by h/2 and one
// approached from above leads by h/2 (discretised at the sample rate).
template <int N>
double VirtualRigT<N>::flexSensor(int i, double seen) {
  using C = VirtualRigConfig;
  const double half = 0.5 * C::segmentValue(cfg_.flex_hysteresis, i, 0.0);
  double& y = play_[i];
  y = std::min(std::max(y, seen - half), seen + half);
  return C::segmentValue(cfg_.flex_offset, i, 0.0) + C::segmentValue(cfg_.flex_drift, i, 0.0) * t_ +
         C::segmentValue(cfg_.flex_scale, i, 1.0) * y;
}

// Frame j is due at j / rate and captured at the first sample at or after that; it reaches
// the measurement `latency` after its capture. Frames leave the queue in capture order, so
// the measurement always holds the newest released frame.
template <int N>
void VirtualRigT<N>::sampleCamera() {
  const CameraConfig& cam = cfg_.camera;
  const std::size_t cap = camera_queue_.size();
  constexpr double eps = 1e-9;  // [s]: frame times and sample times are both exact quotients
  while (double(camera_frame_) / cam.rate <= t_ + eps && camera_count_ < cap) {  // frame j = camera_frame_ is due at j / rate
    TipSample f;
    f.t = t_;
    f.seq = ++camera_frame_;  // frames count from 1: seq 0 is the empty sample before any
    const bool lost = (t_ >= cam.dropout_start && t_ < cam.dropout_end) ||
                      (cam.drop_probability > 0.0 && uniform_(camera_rng_) < cam.drop_probability);
    f.valid = !lost;
    if (lost) {
      f.x = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    } else {
      f.x = tip();
      f.x.x() += cam.noise * camera_gauss_(camera_rng_);
      f.x.y() += cam.noise * camera_gauss_(camera_rng_);
    }
    camera_queue_[(camera_head_ + camera_count_) % cap] = f;
    ++camera_count_;
  }
  while (camera_count_ > 0 && camera_queue_[camera_head_].t + cam.latency <= t_ + eps) {
    meas_.tips[0] = camera_queue_[camera_head_];
    camera_head_ = (camera_head_ + 1) % cap;
    --camera_count_;
  }
}

template <int N>
Vec2 VirtualRigT<N>::tip() const {
  if (beta_ == 0.0 && beta1_ == 0.0) return tipFromLengths(x_.q, truth_.length);  // no Jacobians needed
  computeKinematics(truth_, data_, x_.q);
  return deflect(data_.tip, junction());
}

template <int N>
Vec2 VirtualRigT<N>::tipVelocity() const {
  computeKinematics(truth_, data_, x_.q);
  return rotation(beta_ + beta1_) * (data_.J_tip * x_.dq);
}

template <int N>
void VirtualRigT<N>::tipState(Vec2& position, Vec2& velocity) const {
  computeKinematics(truth_, data_, x_.q);
  position = deflect(data_.tip, junction());
  velocity = rotation(beta_ + beta1_) * (data_.J_tip * x_.dq);
}

template <int N>
void VirtualRigT<N>::overrideFlex(int i, double value) {
  if (i < 0 || i >= truth_.n()) throw std::out_of_range("VirtualRig::overrideFlex: bad channel");
  flex_override_[i] = value;
  has_flex_override_[i] = true;
}

template <int N>
void VirtualRigT<N>::overridePressure(int i, double value) {
  if (i < 0 || i >= truth_.n()) throw std::out_of_range("VirtualRig::overridePressure: bad channel");
  p_override_[i] = value;
  has_p_override_[i] = true;
}

template <int N>
void VirtualRigT<N>::clearOverrides() {
  has_flex_override_.setConstant(false);
  has_p_override_.setConstant(false);
}

template class VirtualRigT<2>;
template class VirtualRigT<Dynamic>;

}  // namespace softgrip
