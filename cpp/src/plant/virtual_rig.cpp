#include "softgrip/plant/virtual_rig.hpp"

#include <cmath>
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
  throw InvalidRigConfig("VirtualRigConfig: " + key + " " + what);
}

void requirePositive(const std::string& key, double v) {
  if (!(std::isfinite(v) && v > 0.0)) {
    std::ostringstream os;
    os << "= " << v << " must be finite and > 0";
    bad(key, os.str());
  }
}

void requireNonNegative(const std::string& key, double v) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    std::ostringstream os;
    os << "= " << v << " must be finite and >= 0";
    bad(key, os.str());
  }
}

}  // namespace

void VirtualRigConfig::validate() const {
  requirePositive("sample_rate", sample_rate);
  if (time_constant.empty()) bad("time_constant", "needs at least one entry [s]");
  for (size_t i = 0; i < time_constant.size(); ++i)
    requireNonNegative("time_constant[" + std::to_string(i) + "]", time_constant[i]);
  requirePositive("rate_limit", rate_limit);
  requirePositive("p_max", p_max);
  requireNonNegative("flex_noise", flex_noise);
  requireNonNegative("flex_quantum", flex_quantum);
  requireNonNegative("flex_cutoff", flex_cutoff);
  if (flex_order < 1 || flex_order > kMaxFlexOrder)
    bad("flex_order", "= " + std::to_string(flex_order) + " must be an integer in [1, " +
                          std::to_string(kMaxFlexOrder) + "] (first-order sections in cascade)");
  requireNonNegative("flex_delay", flex_delay);
  if (flex_delay > kMaxFlexDelay) {
    std::ostringstream os;
    os << "= " << flex_delay << " s exceeds the longest modelled delay " << kMaxFlexDelay << " s";
    bad("flex_delay", os.str());
  }
  requireNonNegative("pressure_noise", pressure_noise);
  requireNonNegative("base_compliance", base_compliance);
  if (substeps < 0) bad("substeps", "must be >= 0 (0 = automatic)");
  if (obstacle.enabled) {
    if (!obstacle.point.allFinite()) bad("obstacle.point", "must be finite");
    if (!(obstacle.normal.allFinite() && obstacle.normal.norm() > 1e-12))
      bad("obstacle.normal", "must be a finite non-zero vector");
    requireNonNegative("obstacle.stiffness", obstacle.stiffness);
    requireNonNegative("obstacle.damping", obstacle.damping);
  }
  if (force.enabled) {
    if (force.times.empty()) {
      if (!(std::isfinite(force.start) && !std::isnan(force.end) && force.end >= force.start))
        bad("force.start/end", "must satisfy start <= end (start finite)");
      if (!force.force.allFinite()) bad("force.force", "must be finite");
    } else {
      if (force.forces.size() != force.times.size())
        bad("force.forces", "needs one force per entry of force.times");
      for (size_t i = 0; i < force.times.size(); ++i) {
        if (!std::isfinite(force.times[i]) || (i > 0 && !(force.times[i] > force.times[i - 1])))
          bad("force.times[" + std::to_string(i) + "]", "must be finite and strictly increasing");
        if (!force.forces[i].allFinite())
          bad("force.forces[" + std::to_string(i) + "]", "must be finite");
      }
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
  for (auto* v : {&p_, &p_mid_, &p_cmd_, &tau_, &flex_override_, &p_override_}) v->setZero(n);
  flex_state_.setZero(cfg_.flex_order, n);
  // Delay line of true angles: q(t_k - d) needs samples k - m and k - m - 1, m = floor(d / T).
  delay_samples_ = cfg_.flex_delay * cfg_.sample_rate;
  delay_line_.setZero(static_cast<Eigen::Index>(std::floor(delay_samples_)) + 2, n);
  has_flex_override_.setConstant(n, false);
  has_p_override_.setConstant(n, false);
  meas_.q.setZero(n);
  meas_.p.setZero(n);
  for (int i = 0; i < n; ++i) tau_[i] = cfg_.timeConstant(i);
  if (cfg_.obstacle.enabled) normal_ = cfg_.obstacle.normal.normalized();
  substeps_ = cfg_.substeps;
  if (substeps_ == 0) {
    const double k = cfg_.obstacle.enabled ? cfg_.obstacle.stiffness : 0.0;
    const double c = cfg_.obstacle.enabled ? cfg_.obstacle.damping : 0.0;
    substeps_ = cfg_.integrator == Method::Rk4
                    ? rk4Substeps(truth_, Vec<N>::Zero(n).eval(), cfg_.period(), k, c)
                    : std::max(1, static_cast<int>(std::ceil(cfg_.period() / kRos2MaxStep - 1e-9)));
  }
  reset(Vec<N>::Zero(n));
}

template <int N>
void VirtualRigT<N>::reset(const Vec<N>& q0) {
  if (q0.size() != truth_.n() || !q0.allFinite())
    throw std::invalid_argument("VirtualRig::reset: q0 needs n finite entries [rad]");
  x_.q = q0;
  x_.dq.setZero();
  p_.setZero();
  p_cmd_.setZero();
  for (Eigen::Index j = 0; j < flex_state_.rows(); ++j) flex_state_.row(j) = q0.transpose();
  for (Eigen::Index j = 0; j < delay_line_.rows(); ++j) delay_line_.row(j) = q0.transpose();
  t_ = 0.0;
  beta_ = 0.0;
  f_tip_.setZero();
  step_count_ = 0;
  const std::uint64_t a = splitmix64(cfg_.seed), b = splitmix64(a);
  std::seed_seq seq{static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(a >> 32),
                    static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(b >> 32)};
  rng_.seed(seq);
  gauss_.reset();
  sample();
}

template <int N>
void VirtualRigT<N>::setCommand(const Vec<N>& p_cmd) {
  for (int i = 0; i < truth_.n(); ++i) {
    const double c = p_cmd[i];
    // A non-finite command vents the chamber (what the valve driver does with garbage).
    p_cmd_[i] = std::isfinite(c) ? std::clamp(c, 0.0, cfg_.p_max) : 0.0;
  }
}

// Exact step of the first-order lag over h, then the valve's slew limit and saturation.
template <int N>
void VirtualRigT<N>::updatePressure(double h) {
  const double max_dp = cfg_.rate_limit * h;
  for (int i = 0; i < truth_.n(); ++i) {
    const double gain = tau_[i] > 0.0 ? -std::expm1(-h / tau_[i]) : 1.0;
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
bool VirtualRigT<N>::inContact(const Mat2& R) const {
  computeKinematics(truth_, data_, x_.q);
  return -normal_.dot(R * data_.tip - cfg_.obstacle.point) > 0.0;
}

template <int N>
void VirtualRigT<N>::advance() {
  const double T = cfg_.period();
  const double h = T / substeps_;
  const ObstacleConfig& ob = cfg_.obstacle;
  for (int s = 0; s < substeps_; ++s) {
    const double ts = t_ + s * h;
    p_mid_ = p_;
    updatePressure(h);
    p_mid_ = 0.5 * (p_mid_ + p_);  // mean chamber pressure over the sub-step (2nd order)
    const Vec2 f_ext = externalForce(ts);
    const Mat2 R = rotation(beta_);  // finger turned by beta about its base
    // Force on the tip in the PCC (undeflected) frame, seen at every RK4 stage.
    auto force = [&](const Vec2& tip, const Vec2& v) -> Vec2 {
      Vec2 f = f_ext;
      if (ob.enabled) {
        const Vec2 tw = R * tip, vw = R * v;
        const double depth = -normal_.dot(tw - ob.point);
        if (depth > 0.0) f += normal_ * std::max(0.0, ob.stiffness * depth - ob.damping * normal_.dot(vw));
      }
      f_tip_ = f;
      return R.transpose() * f;
    };
    if (cfg_.integrator == Method::Rk4) {
      rk4_.stepWithForce(truth_, data_, x_, p_mid_, force, h);
    } else {
      // While in contact the wall's stiffness k n n^T and damping c n n^T (turned into the
      // PCC frame) enter ROS2's W matrix: the stiff contact then stays stable at 1 ms steps.
      Mat2 k_tip = Mat2::Zero(), c_tip = Mat2::Zero();
      if (ob.enabled && inContact(R)) {
        const Vec2 n_pcc = R.transpose() * normal_;
        const Mat2 nn = n_pcc * n_pcc.transpose();
        k_tip = ob.stiffness * nn;
        c_tip = ob.damping * nn;
      }
      ros2_.stepWithForce(truth_, data_, x_, p_mid_, force, h, k_tip, c_tip);
    }
    if (cfg_.base_compliance > 0.0) {
      // Quasi-static rotational compliance at the base (chapter 6): beta follows the moment
      // of the tip force about the base, lagged by one sub-step (no extra state).
      computeKinematics(truth_, data_, x_.q);
      const Vec2 tw = rotation(beta_) * data_.tip;
      const double moment = tw.y() * f_tip_.x() - tw.x() * f_tip_.y();
      beta_ = cfg_.base_compliance * moment;
    }
  }
  ++step_count_;
  // k / rate, not k * (1 / rate): no drift from summing periods, and the correctly rounded
  // time, as the rig loop computes it from microsecond stamps (bit-identical runs)
  t_ = static_cast<double>(step_count_) / cfg_.sample_rate;
  sample();
}

template <int N>
void VirtualRigT<N>::sample() {
  const int n = truth_.n();
  const double a = cfg_.flex_cutoff > 0.0
                       ? -std::expm1(-2.0 * M_PI * cfg_.flex_cutoff * cfg_.period())
                       : 1.0;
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
    double x = seen + cfg_.flex_noise * gauss_(rng_);
    // Identical first-order sections in cascade, each discretised exactly (step invariant);
    // settled at reset: the filters start on the first reading.
    for (Eigen::Index j = 0; j < flex_state_.rows(); ++j) {
      double& y = flex_state_(j, i);
      y = step_count_ == 0 ? x : y + a * (x - y);
      x = y;
    }
    double y = x;
    if (cfg_.flex_quantum > 0.0) y = cfg_.flex_quantum * std::round(y / cfg_.flex_quantum);
    meas_.q[i] = has_flex_override_[i] ? flex_override_[i] : y;
    const double pm = p_[i] + cfg_.pressure_noise * gauss_(rng_);
    meas_.p[i] = has_p_override_[i] ? p_override_[i] : pm;
  }
}

template <int N>
Vec2 VirtualRigT<N>::tip() const {
  computeKinematics(truth_, data_, x_.q);
  return rotation(beta_) * data_.tip;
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
