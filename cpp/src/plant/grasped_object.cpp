#include "softgrip/plant/grasped_object.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace softgrip {
namespace {

// Bounds from the settings tables (grasped_object.hpp), the key named with its table.
template <class S>
void validateBy(const settings::Table<S>& table, const S& s, const std::string& group) {
  if (const auto v = settings::firstViolation(table, s))
    throw InvalidRigConfig(group + "." + v->first, "GripperRigConfig: " + group + "." + v->first + " = " + v->second);
}

// The object's angle turns its x axis from +x towards +y: axis (cos, sin), the angle of a
// line as atan2(dy, dx). A material point r (from the centre) then moves at omega * perp(r)
// and a force F at r has the torque cross(r, F).
Mat2 objectRotation(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat2 R;
  R << c, -s, s, c;
  return R;
}

Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
double signOf(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

void GraspedObjectConfig::validate() const { validateBy(graspedObjectSettings(), *this, "object"); }

void FingertipContactConfig::validate() const { validateBy(fingertipContactSettings(), *this, "contact"); }

void SupportConfig::validate() const {
  validateBy(supportSettings(), *this, "support");
  if (std::isfinite(remove_at) && std::isfinite(return_at) && !(return_at > remove_at))
    throw InvalidRigConfig("support.return_at", "GripperRigConfig: support.return_at = " + std::to_string(return_at) +
                                                    " s must come after support.remove_at (the support is put back "
                                                    "only once it has been taken away)");
}

GraspedObject::GraspedObject(const GraspedObjectConfig& object, const FingertipContactConfig& contact,
                             const SupportConfig& support)
    : obj_(object), con_(contact), sup_(support) {
  obj_.validate();
  con_.validate();
  sup_.validate();
  inertia_ = obj_.inertiaInUse();
  reset(Vec3::Zero());
}

int GraspedObject::check(int i) {
  if (i != 0 && i != 1) throw std::out_of_range("GraspedObject: tip index must be 0 or 1");
  return i;
}

void GraspedObject::reset(const Vec3& pose, const Vec3& velocity, double t0) {
  if (!pose.allFinite() || !velocity.allFinite())
    throw std::invalid_argument("GraspedObject::reset: pose and velocity must be finite");
  pose_ = pose;
  R_ = objectRotation(pose_[2]);
  vel_ = velocity;
  t_ = last_contact_t_ = t0;
  drop_time_ = -1.0;
  for (int i = 0; i < 2; ++i) {
    anchor_[i] = Anchor{};
    contact_[i] = ContactState{};
  }
  support_present_ = sup_.enabled;
  support_y_ = support_start_y_ = lowestCorner(pose_, R_);
  slideAnchors();  // anchors of the tips already touching, and the contact states
}

void GraspedObject::setSupport(bool present) {
  if (!sup_.enabled || present == support_present_) return;
  support_present_ = present;
  // Put back, it comes up until it touches the object's lowest corner, never into the object.
  if (present) support_y_ = std::max(support_start_y_, lowestCorner(pose_, R_));
}

std::array<Vec2, 4> GraspedObject::corners(const Mat2& R) const {
  const double h = 0.5 * obj_.side;
  return {R * Vec2(h, h), R * Vec2(-h, h), R * Vec2(h, -h), R * Vec2(-h, -h)};
}

double GraspedObject::lowestCorner(const Vec3& x, const Mat2& R) const {
  double y = -std::numeric_limits<double>::infinity();
  for (const Vec2& r : corners(R)) y = std::max(y, x[1] + r.y());
  return y;
}

// Each corner below the surface (y down) is pushed up by k d + c d' (never pulled) and
// dragged along it by the regularised Coulomb force -mu f_n tanh(v / v0).
Vec3 GraspedObject::supportWrench(const Vec3& x, const Mat2& R, const Vec3& xd) const {
  Vec3 w = Vec3::Zero();
  if (!support_present_) return w;
  for (const Vec2& r : corners(R)) {
    const double depth = x[1] + r.y() - support_y_;
    if (depth <= 0.0) continue;
    const Vec2 v = xd.head<2>() + xd[2] * perp(r);
    const double fn = std::max(0.0, sup_.stiffness * depth + sup_.damping * v.y());
    const Vec2 f(-sup_.friction * fn * std::tanh(v.x() / sup_.slip_speed), -fn);
    w.head<2>() += f;
    w[2] += cross(r, f);
  }
  return w;
}

double GraspedObject::supportForce() const { return -supportWrench(pose_, R_, vel_)[1]; }

void GraspedObject::setTip(int i, const Vec2& position, const Vec2& velocity) {
  tip_[check(i)] = position;
  tip_vel_[i] = velocity;
}

// Signed distance of the tip ball to the square: in the object frame the nearest face (inside)
// or the nearest point of a face or corner (outside); depth = radius - distance.
GraspedObject::Eval GraspedObject::evaluate(const Vec2& w, const Vec2& v, const Vec3& x, const Mat2& R,
                                            const Vec3& xd, const Anchor& a) const {
  Eval e;
  const Vec2 c = x.head<2>();
  const Vec2 p = R.transpose() * (w - c);
  const double half = 0.5 * obj_.side;
  const Vec2 q = p.cwiseAbs() - Vec2::Constant(half);
  double sdf;
  Vec2 n_local;
  if (q.x() > 0.0 || q.y() > 0.0) {
    const Vec2 g = q.cwiseMax(0.0);
    sdf = g.norm();
    n_local = Vec2(signOf(p.x()) * g.x(), signOf(p.y()) * g.y()) / sdf;
  } else if (q.x() > q.y()) {
    sdf = q.x();
    n_local = Vec2(signOf(p.x()), 0.0);
  } else {
    sdf = q.y();
    n_local = Vec2(0.0, signOf(p.y()));
  }
  e.depth = con_.tip_radius - sdf;
  if (!(e.depth > 0.0)) return e;
  e.touching = true;
  e.normal = R * n_local;
  e.tangent = perp(e.normal);
  e.point = c + R * (p - sdf * n_local);
  const Vec2 v_point = xd.head<2>() + xd[2] * perp(e.point - c);
  const Vec2 v_rel = v - v_point;
  e.fn = std::max(0.0, con_.stiffness * e.depth - con_.damping * e.normal.dot(v_rel));
  if (a.set) e.stretch = e.tangent.dot(e.point - (c + R * a.local));
  const double trial = -(con_.tangential_stiffness * e.stretch + con_.tangential_damping * e.tangent.dot(v_rel));
  const double limit = con_.friction * e.fn;
  e.clipped = std::abs(trial) > limit;
  e.ft = e.clipped ? signOf(trial) * limit : trial;
  return e;
}

Vec2 GraspedObject::tipForce(int i, const Vec2& w, const Vec2& v) const {
  return evaluate(w, v, pose_, R_, vel_, anchor_[check(i)]).onTip();
}

void GraspedObject::tipJacobians(int i, const Vec2& w, Mat2& stiffness, Mat2& damping) const {
  const Eval e = evaluate(w, tip_vel_[check(i)], pose_, R_, vel_, anchor_[i]);
  if (!e.touching) {
    stiffness.setZero();
    damping.setZero();
    return;
  }
  const Mat2 nn = e.normal * e.normal.transpose(), tt = Mat2::Identity() - nn;
  stiffness = con_.stiffness * nn + con_.tangential_stiffness * tt;
  damping = con_.damping * nn + con_.tangential_damping * tt;
}

Vec3 GraspedObject::acceleration(const Vec3& x, const Vec3& xd) const {
  Vec2 f = obj_.mass * obj_.gravity + obj_.pushAt(t_);
  double torque = 0.0;
  const Mat2 R = objectRotation(x[2]);
  for (int i = 0; i < 2; ++i) {
    const Eval e = evaluate(tip_[i], tip_vel_[i], x, R, xd, anchor_[i]);
    if (!e.touching) continue;
    const Vec2 on_object = -e.onTip();
    f += on_object;
    torque += cross(e.point - x.head<2>(), on_object);
  }
  const Vec3 s = supportWrench(x, R, xd);
  f += s.head<2>();
  torque += s[2];
  return Vec3(f.x() / obj_.mass, f.y() / obj_.mass, torque / inertia_);
}

// Velocity Verlet (kick-drift-kick) with the tips and anchors frozen: exact for the constant
// gravity of free fall, second order and symplectic for the conservative (frictionless,
// undamped) contact; the velocity-dependent forces use the half-step velocity.
void GraspedObject::step(double h) {
  h_ = h;
  const Vec3 v_half = vel_ + 0.5 * h * acceleration(pose_, vel_);
  pose_ += h * v_half;
  R_ = objectRotation(pose_[2]);
  vel_ = v_half + 0.5 * h * acceleration(pose_, v_half);
  t_ += h;
  slideAnchors();
  detectDrop();
}

// The elasto-plastic anchor: a contact that starts anchors at its point; while the spring
// would pull harder than mu f_n the anchor moves along the face until it pulls exactly
// mu f_n (the damper's share is clipped in the force, not remembered here).
void GraspedObject::slideAnchors() {
  const Mat2& R = R_;
  const Vec2 c = pose_.head<2>();
  for (int i = 0; i < 2; ++i) {
    Anchor& a = anchor_[i];
    ContactState& s = contact_[i];
    Eval e = evaluate(tip_[i], tip_vel_[i], pose_, R_, vel_, a);
    s.sliding = false;
    s.slip_speed = 0.0;
    if (!e.touching) {
      a.set = false;
      s.in_contact = false;
      s.normal_force = s.tangential_force = s.depth = 0.0;
      continue;
    }
    if (!a.set) {
      a.set = true;
      a.local = R.transpose() * (e.point - c);
    } else {
      const double limit = con_.friction * e.fn / con_.tangential_stiffness;  // longest stick stretch [m]
      if (std::abs(e.stretch) > limit) {
        const double moved = e.stretch - signOf(e.stretch) * limit;
        a.local = R.transpose() * (c + R * a.local + moved * e.tangent - c);
        s.slip_distance += std::abs(moved);
        s.sliding = true;
        s.slip_speed = h_ > 0.0 ? std::abs(moved) / h_ : 0.0;
      }
    }
    e = evaluate(tip_[i], tip_vel_[i], pose_, R_, vel_, a);
    s.in_contact = true;
    s.normal_force = e.fn;
    s.tangential_force = e.ft;
    s.point = e.point;
    s.normal = e.normal;
    s.depth = e.depth;
  }
}

void GraspedObject::detectDrop() {
  if (dropped()) return;
  // Resting on the support is not a drop: it is where the object is picked from and placed.
  if (support_present_ && lowestCorner(pose_, R_) > support_y_) {
    last_contact_t_ = t_;
    return;
  }
  if (contact_[0].in_contact || contact_[1].in_contact) last_contact_t_ = t_;
  const double below = pose_[1] - 0.5 * (tip_[0].y() + tip_[1].y());  // y points down
  if (t_ - last_contact_t_ >= kDropNoContact - 1e-12 || below > obj_.side) drop_time_ = t_;
}

double GraspedObject::energy() const {
  const Vec2 v = vel_.head<2>();
  double e = 0.5 * obj_.mass * v.squaredNorm() + 0.5 * inertia_ * vel_[2] * vel_[2] -
             obj_.mass * obj_.gravity.dot(pose_.head<2>());
  for (int i = 0; i < 2; ++i) {
    const Eval c = evaluate(tip_[i], tip_vel_[i], pose_, R_, vel_, anchor_[i]);
    if (c.touching)
      e += 0.5 * con_.stiffness * c.depth * c.depth + 0.5 * con_.tangential_stiffness * c.stretch * c.stretch;
  }
  if (support_present_)
    for (const Vec2& r : corners(R_)) {
      const double depth = pose_[1] + r.y() - support_y_;
      if (depth > 0.0) e += 0.5 * sup_.stiffness * depth * depth;
    }
  return e;
}

}  // namespace softgrip
