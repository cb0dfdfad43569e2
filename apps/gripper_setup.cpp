#include "gripper_setup.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "rig_setup.hpp"
#include "softgrip/control/controller_factory.hpp"

namespace softgrip::apps {

namespace {
FingerModelT<2> scaledThesis(const RigConfig& c) {
  FingerModelT<2> est = FingerModelT<2>::thesis();
  est.mass *= c.controller.estimate_scale;
  est.stiffness *= c.controller.estimate_scale;
  est.damping *= c.controller.estimate_scale;
  return est;
}
}  // namespace

std::unique_ptr<GripperControllerT> makeGripperController(const RigConfig& c, const std::string& name,
                                                          const IdentifiedParams* finger1) {
  const FingerModelT<2> est1 = finger1 != nullptr ? finger1->model : scaledThesis(c);
  const FingerModelT<2> est2 =
      c.gripper.finger2_params.empty() ? scaledThesis(c) : loadIdentifiedParams(c.gripper.finger2_params).model;
  ShapedLockedGains g = c.gripper.gains;
  g.p_max = c.loop.segment[0].p_max_bar;
  for (int i = 1; i < 4; ++i) g.p_max = std::min(g.p_max, c.loop.segment[i].p_max_bar);
  g.rate_limit = c.loop.rate_limit_bar_per_s;  // (the supervisor's: the controller knows its slope)
  g.use_camera_tips = c.tip.source != "none";  // the gripper run reads camera tips from the tip stream
  GripperFrame frame;
  frame.base_separation = c.gripper.base_separation;
  try {
    return softgrip::makeGripperController(name, est1, est2, frame, g);  // the one name table
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("gripper controller: ") + e.what());
  }
}

std::shared_ptr<GraspReferenceGenerator> makeGraspReference(const std::string& spec) {
  if (spec == "thesis-7") return thesisGraspReference();
  if (spec.rfind("sine:", 0) == 0) {
    std::vector<double> v;
    std::stringstream ss(spec.substr(5));
    std::string item;
    while (std::getline(ss, item, ',')) {
      try {
        std::size_t used = 0;
        const double d = std::stod(item, &used);
        if (used != item.size() || !std::isfinite(d)) throw std::invalid_argument(item);
        v.push_back(d);
      } catch (const std::exception&) {
        throw ConfigError("gripper reference " + spec + ": '" + item + "' is not a number");
      }
    }
    if (v.size() != 7) throw ConfigError("gripper reference " + spec + ": expected sine:CX,CY,AX,AY,OMEGA,EX,EY");
    return sinusoidGraspReference(Vec2(v[0], v[1]), Vec2(v[2], v[3]), Vec2(v[4], v[4]), Vec2::Zero(),
                                  Vec2(v[5], v[6]));
  }
  throw ConfigError("gripper reference '" + spec + "': expected thesis-7 or sine:CX,CY,AX,AY,OMEGA,EX,EY");
}

GripperRigConfig gripperRigConfig(const RigConfig& c) {
  GripperRigConfig g;
  g.finger[0] = virtualRigConfig(c);
  // The cameras stand in for the tip stream: on when the run reads one (the offline twin's tips).
  g.finger[0].camera.enabled = c.tip.source != "none";
  g.finger[1] = g.finger[0];
  g.finger[1].seed = c.virtual_rig.plant.seed + 1;  // independent noise on the second finger
  g.finger[1].p_max = std::max(c.loop.segment[2].p_max_bar, c.loop.segment[3].p_max_bar);
  g.frame.base_separation = c.gripper.base_separation;
  g.object_enabled = c.gripper.object;
  g.support = c.gripper.support;
  return g;
}

Vec<4> graspStartAngles(const GripperRigConfig& g, const Vec2& p, double settle_s, bool against_faces) {
  const double face = 0.5 * g.frame.base_separation - 0.5 * g.object.side;  // in each finger's own frame
  Vec<4> q0;
  for (int i = 0; i < 2; ++i) {
    VirtualRigConfig fc = g.finger[i];
    fc.obstacle.enabled = against_faces;
    fc.obstacle.point = Vec2(face, 0.0);
    fc.obstacle.normal = Vec2(-1.0, 0.0);
    fc.obstacle.stiffness = g.contact.stiffness;
    fc.obstacle.damping = g.contact.damping;
    fc.camera.enabled = false;
    fc.substeps = 0;
    VirtualRigT<2> lone(FingerModelT<2>::thesis(), fc);
    lone.reset(Vec2::Zero());
    lone.setCommand(p);
    const long periods = std::lround(settle_s * fc.sample_rate);
    for (long k = 0; k < periods; ++k) lone.advance();
    q0.segment<2>(2 * i) = lone.q();
  }
  return q0;
}

GripperStart gripperStart(const RigConfig& c, const GripperRigConfig& g) {
  GripperStart s;
  const Vec2 p = c.gripper.start_pressure;
  if (!g.object_enabled) {
    s.q0 << c.virtual_rig.q0, c.gripper.q0_finger2;
    return s;
  }
  s.p0 << p, p;
  s.pressurised = true;
  const bool open = g.support.enabled;
  s.q0 = graspStartAngles(g, p, 3.0, /*against_faces=*/!open);
  if (!open) return s;
  // Open around the object on its support: the object goes between the tips (the rig's reset),
  // so each tip must stand clear of its face.
  GripperRig probe(FingerModelT<2>::thesis(), FingerModelT<2>::thesis(), g);
  probe.reset(s.q0);
  s.gap = 0.5 * (probe.tip(0) - probe.tip(1)).norm() - 0.5 * g.object.side - g.contact.tip_radius;
  if (!(s.gap > 0.0)) {
    std::ostringstream os;
    os << "gripper.start_pressure_bar: with gripper.support the fingers start open around the object, but at ["
       << p[0] << ", " << p[1] << "] bar their tips stand " << 1e3 * (probe.tip(0) - probe.tip(1)).norm()
       << " mm apart, inside the " << 1e3 * g.object.side << " mm object: lower the pressures";
    throw ConfigError(os.str());
  }
  return s;
}

GripperRigPlant::GripperRigPlant(const RigConfig& c, const GripperRigConfig& g)
    : rig_(FingerModelT<2>::thesis(), FingerModelT<2>::thesis(), g), start_(gripperStart(c, rig_.config())) {
  rig_.reset(start_.q0);  // (places the object centred between the tips, turned to their line)
  if (start_.pressurised) rig_.reset(start_.q0, rig_.objectPose(), start_.p0);
  start_pose_ = rig_.objectPose();
}

void GripperRigPlant::read(double q[2], double p[2]) const {
  const MeasurementT<4>& m = rig_.measurement();
  for (int i = 0; i < 4; ++i) q[i] = m.q[i], p[i] = m.p[i];
}

void GripperRigPlant::report(std::FILE* out) const {
  const Vec3 pose = rig_.objectPose(), vel = rig_.objectVelocity();
  const Vec<4> pc = rig_.chamberPressure();
  std::fprintf(out,
               "gripper_final object_enabled=%d object_x_m=%.6f object_y_m=%.6f object_angle_rad=%.6f dropped=%d "
               "drop_time_s=%.4f p_chamber_bar=%.4f,%.4f,%.4f,%.4f object_speed_m_s=%.6f support_present=%d "
               "support_force_N=%.5f start_gap_m=%.6f start_x_m=%.6f start_y_m=%.6f\n",
               rig_.config().object_enabled ? 1 : 0, pose[0], pose[1], pose[2], rig_.dropped() ? 1 : 0,
               rig_.dropTime(), pc[0], pc[1], pc[2], pc[3], vel.head<2>().norm(), rig_.supportPresent() ? 1 : 0,
               rig_.supportPresent() ? rig_.object().supportForce() : 0.0, start_.gap, start_pose_[0], start_pose_[1]);
}

}  // namespace softgrip::apps
