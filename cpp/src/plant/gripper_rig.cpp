#include "softgrip/plant/gripper_rig.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "softgrip/model/ros2.hpp"
#include "softgrip/model/stability.hpp"

namespace softgrip {
namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw InvalidRigConfig(key, "GripperRigConfig: " + key + " " + what);
}

std::string fingerKey(int i) { return "finger" + std::to_string(i + 1); }

// The object's Verlet step is stable for omega h < 2; keep omega h <= 0.5 (and the explicit
// damping's rate c h / m_eff likewise), omega^2 <= 2 k (1/m + r^2/I) bounding the fastest mode
// of the object on two contacts of stiffness k at lever arm r (corner + ball radius).
int objectSubsteps(const GripperRigConfig& c) {
  double k = std::max(c.contact.stiffness, c.contact.tangential_stiffness);
  double d = std::max(c.contact.damping, c.contact.tangential_damping);
  if (c.support.enabled) {
    k = std::max(k, c.support.stiffness);
    d = std::max(d, c.support.damping);
  }
  const double r = c.object.side / std::sqrt(2.0) + c.contact.tip_radius;
  const double inv = 1.0 / c.object.mass + r * r / c.object.inertiaInUse();
  const double rate = std::max(std::sqrt(2.0 * k * inv), 2.0 * d * inv);  // [1/s]
  return std::max(1, static_cast<int>(std::ceil(c.finger[0].period() * rate / 0.5 - 1e-9)));
}

}  // namespace

void GripperRigConfig::validate() const {
  for (int i = 0; i < 2; ++i) {
    try {
      finger[i].validate();
    } catch (const InvalidRigConfig& e) {
      std::string what = e.what();
      const std::string prefix = "VirtualRigConfig: ";
      if (what.compare(0, prefix.size(), prefix) == 0) what.erase(0, prefix.size());
      throw InvalidRigConfig("GripperRigConfig: " + fingerKey(i) + "." + what);
    }
  }
  if (finger[1].sample_rate != finger[0].sample_rate) {
    std::ostringstream os;
    os << "= " << finger[1].sample_rate << " Hz must equal finger1.sample_rate = " << finger[0].sample_rate
       << " Hz (the gripper samples both fingers at once)";
    bad("finger2.sample_rate", os.str());
  }
  if (finger[0].substeps > 0 && finger[1].substeps > 0 && finger[0].substeps != finger[1].substeps)
    bad("finger2.substeps", "must equal finger1.substeps (the fingers and the object step together)");
  if (const auto v = settings::firstViolation(gripperFrameSettings(), frame))
    bad(v->first, "= " + v->second);
  object.validate();
  contact.validate();
  support.validate();
}

GripperRigConfig GripperRig::withSubsteps(const FingerModelT<2>& f1, const FingerModelT<2>& f2,
                                          GripperRigConfig c) {
  c.validate();
  // One sub-step count for both fingers and the object: a given one wins; automatic is the
  // longest step every part allows (each finger's own rule with the contact, the object's).
  const int given = std::max(c.finger[0].substeps, c.finger[1].substeps);
  if (given > 0) {
    c.finger[0].substeps = c.finger[1].substeps = given;
    return c;
  }
  if (!c.object_enabled) return c;  // each rig's own automatic rule (checked equal below)
  int n = objectSubsteps(c);
  const FingerModelT<2>* model[2] = {&f1, &f2};
  for (int i = 0; i < 2; ++i) {
    const VirtualRigConfig& f = c.finger[i];
    const double T = f.period();
    if (f.integrator == Method::Rk4) {
      const double k = c.contact.stiffness + (f.obstacle.enabled ? f.obstacle.stiffness : 0.0) +
                       (f.load_cell.enabled ? f.load_cell.stiffness : 0.0);
      const double d = c.contact.damping + (f.obstacle.enabled ? f.obstacle.damping : 0.0) +
                       (f.load_cell.enabled ? f.load_cell.damping : 0.0);
      n = std::max(n, rk4Substeps(*model[i], Vec<2>::Zero().eval(), T, k, d));
    } else {
      n = std::max(n, ros2Substeps(T, kGripperMaxStep));
    }
  }
  c.finger[0].substeps = c.finger[1].substeps = n;
  return c;
}

GripperRig::GripperRig(const FingerModelT<2>& finger1, const FingerModelT<2>& finger2,
                       const GripperRigConfig& cfg)
    : cfg_(withSubsteps(finger1, finger2, cfg)),
      rigs_{{VirtualRigT<2>(finger1, cfg_.finger[0]), VirtualRigT<2>(finger2, cfg_.finger[1])}},
      object_(cfg_.object, cfg_.contact, cfg_.support),
      fields_{{ContactField(*this, 0), ContactField(*this, 1)}} {
  if (rigs_[0].substeps() != rigs_[1].substeps())
    bad("finger2.substeps", "(automatic: " + std::to_string(rigs_[1].substeps()) +
                                ") must equal finger1's (" + std::to_string(rigs_[0].substeps()) +
                                "); give both the same substeps");
  reset(Vec<4>::Zero());
}

int GripperRig::check(int i) {
  if (i != 0 && i != 1) throw std::out_of_range("GripperRig: finger index must be 0 or 1");
  return i;
}

Vec<4> GripperRig::stack(const Vec<2>& a, const Vec<2>& b) {
  Vec<4> v;
  v << a, b;
  return v;
}

Vec2 GripperRig::tip(int finger) const {
  return cfg_.frame.pointToGripper(finger, rigs_[check(finger)].tip());
}

void GripperRig::reset(const Vec<4>& q0) {
  for (int i = 0; i < 2; ++i) rigs_[i].reset(q0.segment<2>(2 * i));
  const Vec2 t1 = tip(0), t2 = tip(1), d = t1 - t2;
  reset(q0, Vec3(0.5 * (t1.x() + t2.x()), 0.5 * (t1.y() + t2.y()), std::atan2(d.y(), d.x())));
}

void GripperRig::reset(const Vec<4>& q0, const Vec3& pose) { reset(q0, pose, Vec<4>::Zero()); }

void GripperRig::reset(const Vec<4>& q0, const Vec3& pose, const Vec<4>& p0) {
  for (int i = 0; i < 2; ++i) rigs_[i].reset(q0.segment<2>(2 * i), p0.segment<2>(2 * i));
  if (cfg_.object_enabled) {
    handTipsToObject();
    object_.reset(pose);
  }
  updateMeasurement();
}

void GripperRig::setCommand(const Vec<4>& p) {
  for (int i = 0; i < 2; ++i) rigs_[i].setCommand(p.segment<2>(2 * i));
}

void GripperRig::handTipsToObject() {
  for (int i = 0; i < 2; ++i) {
    Vec2 w, v;
    rigs_[i].tipState(w, v);
    object_.setTip(i, cfg_.frame.pointToGripper(i, w), GripperFrame::vectorToGripper(i, v));
  }
}

void GripperRig::advance() {
  if (cfg_.object_enabled && cfg_.support.scheduled()) {
    const double t = time();
    object_.setSupport(t < cfg_.support.remove_at || t >= cfg_.support.return_at);
  }
  const int n = substeps();
  const double h = cfg_.finger[0].period() / n;
  for (int s = 0; s < n; ++s) {
    for (int i = 0; i < 2; ++i) rigs_[i].subStep(s, cfg_.object_enabled ? &fields_[i] : nullptr);
    if (cfg_.object_enabled) {
      handTipsToObject();
      object_.step(h);
    }
  }
  for (auto& r : rigs_) r.endPeriod();
  updateMeasurement();
}

void GripperRig::updateMeasurement() {
  const MeasurementT<2>& a = rigs_[0].measurement();
  const MeasurementT<2>& b = rigs_[1].measurement();
  meas_.t = a.t;
  meas_.q = stack(a.q, b.q);
  meas_.p = stack(a.p, b.p);
  meas_.dq.setZero();
  meas_.has_dq = false;
  auto toGripper = [&](int i, const TipSample& s) {
    TipSample g = s;
    if (cfg_.finger[i].camera.enabled) g.x = cfg_.frame.pointToGripper(i, s.x);  // NaN stays NaN
    return g;
  };
  meas_.tips[0] = toGripper(0, a.tips[0]);
  meas_.tips[1] = toGripper(1, b.tips[0]);
}

unsigned GripperRig::provides() const {
  const bool cameras = cfg_.finger[0].camera.enabled && cfg_.finger[1].camera.enabled;
  return kSignalAngles | kSignalPressures | (cameras ? unsigned(kSignalTip) : 0u);
}

ContactState GripperRig::contact(int finger) const {
  return cfg_.object_enabled ? object_.contact(check(finger)) : ContactState{};
}

Vec2 GripperRig::ContactField::force(const Vec2& w, const Vec2& v) const {
  const Vec2 f = g_.object_.tipForce(i_, g_.cfg_.frame.pointToGripper(i_, w), GripperFrame::vectorToGripper(i_, v));
  return GripperFrame::vectorToFinger(i_, f);
}

// The mirror M = diag(s, 1) maps the gripper-frame matrices to the finger's: M K M.
void GripperRig::ContactField::jacobians(const Vec2& w, Mat2& stiffness, Mat2& damping) const {
  g_.object_.tipJacobians(i_, g_.cfg_.frame.pointToGripper(i_, w), stiffness, damping);
  const double s = GripperFrame::mirrorSign(i_);
  for (Mat2* m : {&stiffness, &damping}) {
    (*m)(0, 1) *= s;
    (*m)(1, 0) *= s;
  }
}

}  // namespace softgrip
