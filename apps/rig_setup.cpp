#include "rig_setup.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "softgrip/control/adaptive_gain_presets.hpp"
#include "softgrip/control/cartesian_adaptive_controller.hpp"
#include "softgrip/control/cartesian_fl_controller.hpp"
#include "softgrip/model/kinematics.hpp"
#include "tip_path_csv.hpp"
#include "softgrip/control/constant_pressure_controller.hpp"
#include "softgrip/control/controller_factory.hpp"

namespace softgrip::apps {

namespace {

FingerModelT<2> controllerModel(const RigConfig& c, const IdentifiedParams* params) {
  FingerModelT<2> est = FingerModelT<2>::thesis();
  est.mass *= c.controller.estimate_scale;
  est.stiffness *= c.controller.estimate_scale;
  est.damping *= c.controller.estimate_scale;
  if (params != nullptr) est = params->model;
  return est;
}
}  // namespace

std::unique_ptr<TipControllerT<2>> makeTipController(const RigConfig& c, const std::string& name,
                                                     const IdentifiedParams* params) {
  const double p_max = std::min(c.loop.segment[0].p_max_bar, c.loop.segment[1].p_max_bar);
  const FingerModelT<2> est = controllerModel(c, params);
  CartesianAdaptiveGains ga = c.controller.cartesian_adaptive;  // [controller.cartesian_adaptive]
  ga.p_max = p_max;
  ga.rate_limit = c.loop.rate_limit_bar_per_s;
  CartesianFlGains gf = c.controller.cartesian_fl;  // [controller.cartesian_fl]
  gf.p_max = p_max;
  gf.rate_limit = c.loop.rate_limit_bar_per_s;
  try {
    return softgrip::makeTipController<2>(name, est, ga, gf);  // the one factory and name table
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("--controller ") + e.what());
  }
}

std::shared_ptr<TipReferenceGenerator> makeTipReference(const std::string& spec) {
  if (spec == "thesis-6") return thesisTipReference();
  if (spec.rfind("csv:", 0) == 0) return loadTipPathCsv(spec.substr(4));
  if (spec == "reachable") {
    // 5 mm around the thesis finger's tip at q = (0.9, 1.1) rad, away from its singularity
    const Vec2 centre = tipFromLengths<2>(Vec2(0.9, 1.1), FingerModelT<2>::thesis().length);
    return ellipseTipReference(centre, Vec2(0.005, 0.005), Vec2(1.0, 1.0), Vec2(0.0, M_PI / 2));
  }
  if (spec.rfind("ellipse:", 0) == 0) {
    double v[5];
    int n = 0;
    std::stringstream ss(spec.substr(8));
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (n == 5) throw ConfigError("tip reference " + spec + ": at most 5 numbers");
      try {
        std::size_t used = 0;
        v[n] = std::stod(item, &used);
        if (used != item.size() || !std::isfinite(v[n])) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw ConfigError("tip reference " + spec + ": '" + item + "' is not a number");
      }
      ++n;
    }
    if (n != 5) throw ConfigError("tip reference " + spec + ": expected ellipse:CX,CY,AX,AY,OMEGA");
    return ellipseTipReference(Vec2(v[0], v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[4]), Vec2(0.0, M_PI / 2));
  }
  throw ConfigError("tip reference '" + spec + "': expected reachable, thesis-6, ellipse:CX,CY,AX,AY,OMEGA or csv:PATH");
}

std::unique_ptr<ControllerT<2>> makeController(const RigConfig& c, const std::string& name,
                                               const IdentifiedParams* params, int finger) {
  const std::size_t s0 = 2 * std::size_t(finger);
  const double p_max = std::min(c.loop.segment[s0].p_max_bar, c.loop.segment[s0 + 1].p_max_bar);
  const FingerModelT<2> est = controllerModel(c, params);
  if (name == "constant") {
    try {
      return std::make_unique<ConstantPressureController2>(Vec2(broadcastGain(c.controller.constant.p, 2, "p")));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("controller.constant.p_bar: ") + e.what());
    }
  }
  const ControllerName* entry = findController(name);
  if (entry == nullptr || entry->fingertip())
    throw ConfigError("--controller " + name + ": expected one of " + controllerNameList());
  try {
    requireFingers(*entry, 1);  // softgrip-rig drives one finger (--gripper, --hand: the others)
  } catch (const std::invalid_argument& e) {
    throw ConfigError("--controller " + name + ": " + e.what());
  }
  AdaptiveSlidingGains a;
  try {
    a = adaptiveGainsPreset<2>(c.controller.adaptive_preset, est,
                               params != nullptr ? params->theta_std : Eigen::VectorXd());
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("controller.adaptive.preset: ") + e.what());
  }
  c.controller.adaptive_keys(a);  // [controller.adaptive]'s keys over the preset
  // the lag estimate needs a start value > 0: with a lag of 0 (lead off) there is none to run
  a.estimate_valve_lag = a.estimate_valve_lag && a.valve_lag.minCoeff() > 0.0;
  a.p_max = p_max;
  // The controller knows the supervisor's slope limit, so that its adaptation laws (and the
  // PID integrator) hold while it binds instead of winding up (docs/control.md).
  a.rate_limit = c.loop.rate_limit_bar_per_s;
  PidGains p = c.controller.pid;  // [controller.pid]
  p.p_max = p_max;
  p.rate_limit = c.loop.rate_limit_bar_per_s;
  try {
    return softgrip::makeController<2>(name, est, p, a);  // aliases resolve in the one name table
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("controller: ") + e.what());
  }
}

std::unique_ptr<ReferenceGenerator2> makeReference(const ReferenceConfig& r) {
  if (r.kind == "hold")
    return std::make_unique<SinusoidReference2>(r.offset, Vec2::Zero(), Vec2::Zero(), Vec2::Zero());
  return std::make_unique<SinusoidReference2>(r.offset, r.amplitude, r.omega, r.phase);
}

VirtualRigConfig virtualRigConfig(const RigConfig& c) {
  VirtualRigConfig v = c.virtual_rig.plant;  // [virtual_rig]
  v.sample_rate = c.loop.rate_hz;
  v.p_max = std::max(c.loop.segment[0].p_max_bar, c.loop.segment[1].p_max_bar);
  return v;
}

FingerModelT<2> plantFinger(const RigConfig& c) {
  if (c.virtual_rig.finger.empty()) return FingerModelT<2>::thesis();
  try {
    return loadIdentifiedParams(c.virtual_rig.finger).model;
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("virtual_rig.finger: ") + e.what());
  }
}

void requireThesisPlant(const RigConfig& c, const char* mode) {
  if (!c.virtual_rig.finger.empty())
    throw ConfigError(std::string(mode) + ": virtual_rig.finger (" + c.virtual_rig.finger +
                      ") sets the plant of one finger or of a hand; the gripper's fingers are the thesis finger");
}

VirtualRigPlant::VirtualRigPlant(const RigConfig& c) : VirtualRigPlant(c, virtualRigConfig(c)) {}

VirtualRigPlant::VirtualRigPlant(const RigConfig& c, const VirtualRigConfig& v) : rig_(plantFinger(c), v) {
  rig_.reset(c.virtual_rig.q0);
}

void VirtualRigPlant::read(double q[2], double p[2]) const {
  const MeasurementT<2>& m = rig_.measurement();
  for (int i = 0; i < 2; ++i) q[i] = m.q[i], p[i] = m.p[i];
}

TipTruthLog::TipTruthLog(std::int64_t period_us, std::size_t rows) : period_us_(period_us) { rows_.reserve(rows); }

void TipTruthLog::write(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("--truth-log " + path + ": cannot write: " + std::strerror(errno));
  std::fputs("board_time_us,t,x_tip,y_tip\n", f);
  for (std::size_t k = 0; k < rows_.size(); ++k)
    std::fprintf(f, "%lld,%.17g,%.17g,%.17g\n", static_cast<long long>((k + 1) * period_us_), rows_[k].t,
                 rows_[k].tip.x(), rows_[k].tip.y());
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("--truth-log " + path + ": write failed");
}

}  // namespace softgrip::apps
