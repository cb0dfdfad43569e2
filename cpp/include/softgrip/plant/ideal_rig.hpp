// IdealRig (plant layer): the exact model as a perfect plant, for testing controllers against their own
// theory (no noise, no pneumatic lag, no quantisation; the measurement includes the true dq
// and a valid, current tip sample every period: a perfect camera).
// It has the shape of the virtual rig (reset / setCommand / advance / measurement) so the
// closed-loop simulator runs on either. Chamber pressure = command, clipped to [0, p_max];
// an optional constant tip force [N] in the base frame acts throughout. The plant is
// integrated with sub-stepped RK4 (default) or, much faster, with the model layer's ROS2.
#pragma once

#include <stdexcept>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/core/pressure_limits.hpp"
#include "softgrip/model/rk4.hpp"
#include "softgrip/model/ros2.hpp"
#include "softgrip/model/simulate.hpp"
#include "softgrip/model/stability.hpp"

namespace softgrip {

struct IdealRigConfig {
  double sample_rate = 1000.0;    ///< controller / measurement rate [Hz]
  /// Rk4: explicit, sub-stepped for stability (rk4Substeps: ~20 per ms); Ros2: the model
  /// layer's L-stable Rosenbrock W-method, one step per period suffices.
  Method integrator = Method::Rk4;
  int substeps = 0;               ///< steps per period (0: rk4Substeps for RK4, 1 for ROS2)
  double p_max = 2.0;             ///< [bar]
  Vec2 tip_force = Vec2::Zero();  ///< constant external tip force [N], base frame
};

template <int N>
class IdealRigT {
 public:
  /// @throw std::invalid_argument on a non-positive sample rate or negative substeps.
  IdealRigT(const FingerModelT<N>& truth, const IdealRigConfig& cfg = IdealRigConfig())
      : truth_(truth), cfg_(cfg), data_(truth), rk4_(truth.n()), ros2_(truth.n()) {
    if (!(cfg.sample_rate > 0.0)) throw std::invalid_argument("ideal rig: sample_rate must be > 0");
    if (cfg.substeps < 0) throw std::invalid_argument("ideal rig: substeps must be >= 0");
    const int n = truth.n();
    x_ = {Vec<N>::Zero(n), Vec<N>::Zero(n)};
    p_ = Vec<N>::Zero(n);
    substeps_ = cfg.substeps;
    reset(Vec<N>::Zero(n));
  }

  void reset(const Vec<N>& q0) {
    x_.q = q0;
    x_.dq.setZero();
    p_.setZero();
    t_ = 0.0;
    k_ = 0;
    if (cfg_.substeps == 0)
      substeps_ = defaultSubsteps(truth_, q0, 1.0 / cfg_.sample_rate, cfg_.integrator);
    updateMeasurement();
  }
  /// Pressure command [bar], held until the next call; clipped to [0, p_max].
  void setCommand(const Vec<N>& p_cmd) {
    for (Eigen::Index i = 0; i < p_.size(); ++i) p_[i] = clampPressure(p_cmd[i], cfg_.p_max);  // in place: no allocation
  }
  /// One sample period of integrator sub-steps.
  void advance() {
    const double h = 1.0 / (cfg_.sample_rate * substeps_);
    if (cfg_.integrator == Method::Ros2) {
      for (int s = 0; s < substeps_; ++s) ros2_.step(truth_, data_, x_, p_, cfg_.tip_force, h);
    } else {
      for (int s = 0; s < substeps_; ++s) rk4_.step(truth_, data_, x_, p_, cfg_.tip_force, h);
    }
    ++k_;
    t_ = double(k_) / cfg_.sample_rate;
    updateMeasurement();
  }

  const MeasurementT<N>& measurement() const { return m_; }
  /// Everything: angles, pressures, rates and the tip.
  unsigned provides() const { return kSignalAngles | kSignalPressures | kSignalRates | kSignalTip; }
  double time() const { return t_; }
  const Vec<N>& q() const { return x_.q; }
  const Vec<N>& dq() const { return x_.dq; }
  const Vec<N>& chamberPressure() const { return p_; }
  Vec2 tip() const { return tip_; }
  Vec2 tipForce() const { return cfg_.tip_force; }
  const IdealRigConfig& config() const { return cfg_; }
  const FingerModelT<N>& truth() const { return truth_; }
  int substeps() const { return substeps_; }

 private:
  void updateMeasurement() {
    m_.t = t_;
    m_.q = x_.q;
    m_.dq = x_.dq;
    m_.p = p_;
    m_.has_dq = true;
    computeKinematics(truth_, data_, x_.q);
    tip_ = data_.tip;
    m_.tips[0].t = t_;
    m_.tips[0].x = tip_;
    m_.tips[0].valid = true;
    m_.tips[0].seq = static_cast<std::uint32_t>(k_);
  }

  FingerModelT<N> truth_;
  IdealRigConfig cfg_;
  FingerDataT<N> data_;
  Rk4T<N> rk4_;
  Ros2T<N> ros2_;
  FingerStateT<N> x_;
  Vec<N> p_;
  MeasurementT<N> m_;
  Vec2 tip_ = Vec2::Zero();
  double t_ = 0.0;
  long k_ = 0;
  int substeps_ = 1;
};

using IdealRig2 = IdealRigT<2>;

}  // namespace softgrip
