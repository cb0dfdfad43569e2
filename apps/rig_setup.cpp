#include "rig_setup.hpp"

#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/pid_controller.hpp"

namespace softgrip::apps {

namespace {
class ConstantController final : public ControllerT<2> {
 public:
  explicit ConstantController(const Vec2& p) : p_(p) {}
  void reset(const MeasurementT<2>&) override {}
  const Vec<2>& step(double, const MeasurementT<2>&, const ReferenceT<2>&) override { return p_; }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "constant"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 2; }

 private:
  Vec2 p_;
  SignalSet signals_;
};

Eigen::VectorXd dyn(const Vec2& v) { return Eigen::VectorXd(v); }
}  // namespace

std::unique_ptr<ControllerT<2>> makeController(const RigConfig& c, const std::string& name) {
  const double p_max = std::min(c.loop.segment[0].p_max_bar, c.loop.segment[1].p_max_bar);
  FingerModelT<2> est = FingerModelT<2>::thesis();
  est.mass *= c.controller.estimate_scale;
  est.stiffness *= c.controller.estimate_scale;
  est.damping *= c.controller.estimate_scale;
  if (name == "adaptive") {
    AdaptiveSlidingGains g;
    g.Kv = dyn(c.controller.Kv);
    g.Kp = dyn(c.controller.Kp);
    g.Lambda = dyn(c.controller.Lambda);
    g.Ld = Eigen::VectorXd::Constant(1, c.controller.Ld);
    g.estimate_force = c.controller.estimate_force;
    g.p_max = p_max;
    return std::make_unique<AdaptiveSlidingControllerT<2>>(est, g);
  }
  if (name == "pid") {
    PidGains g;
    g.kp = dyn(c.controller.kp);
    g.ki = dyn(c.controller.ki);
    g.kd = dyn(c.controller.kd);
    g.p_max = p_max;
    return std::make_unique<PidControllerT<2>>(est.alpha, g);
  }
  if (name == "constant") return std::make_unique<ConstantController>(c.controller.constant_p);
  throw ConfigError("--controller " + name + ": expected adaptive, pid or constant");
}

std::unique_ptr<ReferenceGenerator2> makeReference(const ReferenceConfig& r) {
  if (r.kind == "hold")
    return std::make_unique<SinusoidReference2>(r.offset, Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  return std::make_unique<SinusoidReference2>(r.offset, r.amplitude, r.omega, r.phase);
}

VirtualRigConfig virtualRigConfig(const RigConfig& c) {
  VirtualRigConfig v;
  v.sample_rate = c.loop.rate_hz;
  v.flex_noise = c.virtual_rig.flex_noise;
  v.pressure_noise = c.virtual_rig.pressure_noise;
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
