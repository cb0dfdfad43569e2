#include "rig_setup.hpp"

#include "softgrip/control/adaptive_gain_presets.hpp"
#include "softgrip/control/constant_pressure_controller.hpp"
#include "softgrip/control/controller_factory.hpp"

namespace softgrip::apps {

namespace {
Eigen::VectorXd dyn(const Vec2& v) { return Eigen::VectorXd(v); }
}  // namespace

std::unique_ptr<ControllerT<2>> makeController(const RigConfig& c, const std::string& name,
                                               const IdentifiedParams* params) {
  const double p_max = std::min(c.loop.segment[0].p_max_bar, c.loop.segment[1].p_max_bar);
  FingerModelT<2> est = FingerModelT<2>::thesis();
  est.mass *= c.controller.estimate_scale;
  est.stiffness *= c.controller.estimate_scale;
  est.damping *= c.controller.estimate_scale;
  if (params != nullptr) est = params->model;
  if (name == "constant") return std::make_unique<ConstantPressureController2>(c.controller.constant_p);
  if (name != "adaptive" && name != "adaptive_sliding" && name != "pid")
    throw ConfigError("--controller " + name + ": expected adaptive (adaptive_sliding), pid or constant");
  AdaptiveSlidingGains a;
  try {
    a = adaptiveGainsPreset<2>(c.controller.adaptive_preset, est,
                               params != nullptr ? params->theta_std : Eigen::VectorXd());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("controller.adaptive.preset: ") + e.what());
  }
  a.Kv = dyn(c.controller.Kv);
  a.Kp = dyn(c.controller.Kp);
  a.Lambda = dyn(c.controller.Lambda);
  if (std::isfinite(c.controller.Ld)) a.Ld = Eigen::VectorXd::Constant(1, c.controller.Ld);
  if (std::isfinite(c.controller.s_dead_zone))
    a.s_dead_zone = Eigen::VectorXd::Constant(1, c.controller.s_dead_zone);
  if (std::isfinite(c.controller.leakage)) a.leakage = c.controller.leakage;
  a.estimate_force = c.controller.estimate_force;
  a.force_gain = dyn(c.controller.force_gain);
  a.p_max = p_max;
  // The controller knows the supervisor's slope limit, so that its adaptation laws (and the
  // PID integrator) hold while it binds instead of winding up (docs/control.md).
  a.rate_limit = c.loop.rate_limit_bar_per_s;
  PidGains p;
  p.kp = dyn(c.controller.kp);
  p.ki = dyn(c.controller.ki);
  p.kd = dyn(c.controller.kd);
  p.p_max = p_max;
  p.rate_limit = c.loop.rate_limit_bar_per_s;
  try {
    return softgrip::makeController<2>(name == "adaptive" ? "adaptive_sliding" : name, est, p, a);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("controller: ") + e.what());
  }
}

std::unique_ptr<ReferenceGenerator2> makeReference(const ReferenceConfig& r) {
  if (r.kind == "hold")
    return std::make_unique<SinusoidReference2>(r.offset, Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  return std::make_unique<SinusoidReference2>(r.offset, r.amplitude, r.omega, r.phase);
}

ClosedLoopOptionsT<2> rigSignalPath(const io::SegmentCalibration (&seg)[2], CommandSupervisorT<2>& supervisor,
                                    int command_delay) {
  ClosedLoopOptionsT<2> path;
  path.supervisor = &supervisor;
  const io::SegmentCalibration s[2] = {seg[0], seg[1]};
  path.sense = [s](MeasurementT<2>& m) {
    for (int i = 0; i < 2; ++i) {
      m.q[i] = s[i].flex.toUnits(s[i].flex.toCounts(m.q[i]));
      m.p[i] = s[i].pressure.toUnits(s[i].pressure.toCounts(m.p[i]));
    }
    m.has_dq = false;
  };
  path.actuate = [s](Vec2& u) {
    for (int i = 0; i < 2; ++i) u[i] = s[i].valve.toBar(s[i].valve.toCounts(u[i]));
  };
  path.command_delay = command_delay;
  return path;
}

VirtualRigConfig virtualRigConfig(const RigConfig& c) {
  VirtualRigConfig v;
  v.sample_rate = c.loop.rate_hz;
  v.flex_noise = c.virtual_rig.flex_noise;
  v.pressure_noise = c.virtual_rig.pressure_noise;
  v.flex_order = c.virtual_rig.flex_order;
  v.flex_delay = c.virtual_rig.flex_delay_s;
  v.p_max = std::max(c.loop.segment[0].p_max_bar, c.loop.segment[1].p_max_bar);
  v.seed = c.virtual_rig.seed;
  return v;
}

VirtualRigPlant::VirtualRigPlant(const RigConfig& c) : rig_(FingerModelT<2>::thesis(), virtualRigConfig(c)) {
  rig_.reset(c.virtual_rig.q0);
}

void VirtualRigPlant::read(double q[2], double p[2]) const {
  const MeasurementT<2>& m = rig_.measurement();
  for (int i = 0; i < 2; ++i) q[i] = m.q[i], p[i] = m.p[i];
}

}  // namespace softgrip::apps
