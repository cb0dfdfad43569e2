// GraspedObject: the rigid object a two-finger gripper holds (thesis chapter 7: a 20 mm,
// 20 g square of uniform density), a planar rigid body touched by two fingertips
// (docs/virtual_rig.md, "Two-finger gripper").
//
// The tips are points (optionally balls of radius tip_radius) given in the gripper frame
// (y down) with their velocities; the object never moves them, it only returns the force on
// each. Per contact:
//   - normal: penalty f_n = max(0, k_n d + c_n d'), d the penetration of the tip ball into
//     the square (signed distance to faces and corners), never pulling;
//   - tangential: Coulomb friction as an elasto-plastic anchor: a spring k_t (and damper c_t)
//     from the tip's contact point to a material point of the object's surface; while
//     |f_t| <= mu f_n the anchor stays (stick: a held object sags by f/k_t and then stays),
//     otherwise the anchor slides so that |f_t| = mu f_n (slip). A tanh-regularised law
//     f_t = -mu f_n tanh(v/v0) has no stick: under gravity the object creeps down at a speed
//     ~ v0 for ever, which would turn every "held" grasp into a slow drop.
//   - a point contact transmits no torque about the tip: the object may roll about it.
// step(h) integrates the object with the tips frozen (velocity Verlet: exact in free fall,
// second order and energy-conserving for the frictionless undamped contact), then moves the
// anchors and updates the drop detector.
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "softgrip/core/types.hpp"
#include "softgrip/plant/virtual_rig_config.hpp"  // InvalidRigConfig

namespace softgrip {

using Vec3 = Eigen::Vector3d;

/// The held object: a square of uniform density unless `inertia` says otherwise.
struct GraspedObjectConfig {
  double side = 0.02;                 ///< [m] edge length a (thesis chapter 7: 20 mm)
  double mass = 0.02;                 ///< [kg] (thesis: 20 g)
  double inertia = 0.0;               ///< [kg m^2] about the centre; 0 = uniform square m a^2 / 6
  Vec2 gravity = Vec2(0.0, 9.81);     ///< [m/s^2] gripper frame (y points down)
  /// A force on the object's centre [N] (gripper frame) over [push_start, push_end): a load
  /// put on or into the held object (a part dropped into a cup, a tug), the slip tests' cause.
  Vec2 push = Vec2::Zero();
  double push_start = 1e300;          ///< [s]; none: never
  double push_end = 1e300;            ///< [s]; none: to the end of the run
  /// The push at time t [N].
  Vec2 pushAt(double t) const { return t >= push_start && t < push_end ? push : Vec2::Zero(); }
  /// Inertia in use [kg m^2].
  double inertiaInUse() const { return inertia > 0.0 ? inertia : mass * side * side / 6.0; }
  /// @throw InvalidRigConfig naming the key ("object.mass").
  void validate() const;
};

/// The fingertip-object contact (both tips alike). Defaults: a silicone fingertip pad on a
/// rigid object.
struct FingertipContactConfig {
  /// [N/m] normal penalty stiffness: a silicone pad compressed ~0.1 mm per 0.2 N (the load
  /// cell pad's value, docs/virtual_rig.md).
  double stiffness = 2000.0;
  /// [N s/m] normal damping: damping ratio ~0.16 for the 20 g object on one pad
  /// (2 sqrt(k m) = 12.6 N s/m is critical); silicone is lossy but not dead.
  double damping = 2.0;
  /// Coulomb coefficient mu: silicone on plastic or metal is ~0.8-1.2 (soft pads grip well,
  /// thesis chapter 7 assumes no slip).
  double friction = 1.0;
  /// [N/m] tangential (anchor) stiffness: 2/3 of the normal one, Mindlin's ratio
  /// 2(1 - nu)/(2 - nu) for an incompressible (nu = 0.5) elastic pad.
  double tangential_stiffness = 1333.0;
  /// [N s/m] tangential damping (same ratio to the stiffness as the normal one, rounded).
  double tangential_damping = 1.3;
  /// [m] radius of the fingertip ball; 0 = a point tip (the contact is where the tip point
  /// enters the square). A ball spins freely: no rolling resistance.
  double tip_radius = 0.0;
  /// @throw InvalidRigConfig naming the key ("contact.friction").
  void validate() const;
};

/// A support under the object (a table or a lab jack): a horizontal surface in the gripper
/// frame that the object's corners rest on, so a grasp can be made on an object that is
/// sitting somewhere, lifted off and put back. Its surface starts at the object's bottom at
/// reset (the object rests on it); taken away (setSupport(false)) it is gone, and put back
/// (setSupport(true)) it comes up under the object as far as its start height and no
/// further than the object's lowest corner, so it never appears inside the object.
struct SupportConfig {
  bool enabled = false;        ///< false: no support (the object hangs in the fingers from t = 0)
  double stiffness = 2000.0;   ///< [N/m] normal penalty per corner (the pads' value)
  double damping = 5.0;        ///< [N s/m] per corner: near-critical for 20 g on two corners
  double friction = 0.5;       ///< Coulomb coefficient of the object on the support
  double slip_speed = 1e-3;    ///< [m/s] friction's tanh regularisation (a slow creep, not a stick)
  /// An operator's schedule on the rig's clock [s]: taken away at remove_at, put back at
  /// return_at (GripperRig::advance). For a plant behind a wire, whose controller cannot tell
  /// it when (the virtual rig): infinity leaves it to the runner, which follows the
  /// controller's grasp sequence.
  double remove_at = std::numeric_limits<double>::infinity();
  double return_at = std::numeric_limits<double>::infinity();
  bool scheduled() const { return enabled && std::isfinite(remove_at); }
  /// @throw InvalidRigConfig naming the key ("support.friction").
  void validate() const;
};

/// One fingertip's contact with the object, after the last step.
struct ContactState {
  bool in_contact = false;
  double normal_force = 0.0;      ///< [N] >= 0, on the tip along the outward normal
  double tangential_force = 0.0;  ///< [N] signed along the face tangent (perp of the normal)
  bool sliding = false;           ///< the anchor slid in the last step (|f_t| reached mu f_n)
  /// [m/s] how fast the anchor slid on the object over the last step (0 while it sticks):
  /// the plant's truth of slip, for tests and logs; no controller reads it.
  double slip_speed = 0.0;
  double slip_distance = 0.0;     ///< [m] accumulated sliding of the anchor on the object since reset
  Vec2 point = Vec2::Zero();      ///< [m] contact point on the object's surface, gripper frame
  Vec2 normal = Vec2::Zero();     ///< outward unit normal of the object there
  double depth = 0.0;             ///< [m] penetration of the tip ball (> 0 in contact)
};

class GraspedObject {
 public:
  /// "Dropped" (docs/virtual_rig.md): neither tip touched the object for kDropNoContact s
  /// in a row, or the centre is more than one side below the tips' midpoint (y down).
  static constexpr double kDropNoContact = 0.05;

  /// @throw InvalidRigConfig naming the key of a bad value.
  GraspedObject(const GraspedObjectConfig& object, const FingertipContactConfig& contact,
                const SupportConfig& support = SupportConfig());

  /// Pose (x, y [m], angle [rad]: its x axis is (cos, sin), turned from +x towards +y) and
  /// velocity (vx, vy [m/s], omega [rad/s]), gripper frame;
  /// the clock at t0, anchors released, slip distances and the drop detector cleared.
  void reset(const Vec3& pose, const Vec3& velocity = Vec3::Zero(), double t0 = 0.0);
  /// Fingertip i's position [m] and velocity [m/s], held over the next step(s).
  void setTip(int i, const Vec2& position, const Vec2& velocity);
  /// Take the support away (false) or put it back under the object (true); no effect
  /// without an enabled support.
  void setSupport(bool present);
  bool supportPresent() const { return support_present_; }
  /// The support's surface height [m] (gripper frame, y down; +inf while it is away).
  double supportHeight() const { return support_present_ ? support_y_ : std::numeric_limits<double>::infinity(); }
  /// The upward force the support carries [N] (0 while it is away).
  double supportForce() const;
  /// Advance by h [s] with the tips frozen; then the anchors slide, the drop detector runs.
  void step(double h);

  /// Force on tip i [N] if it were at w moving at v (object, anchors frozen): the field the
  /// finger feels during its own step.
  Vec2 tipForce(int i, const Vec2& w, const Vec2& v) const;
  /// -d tipForce/d w and -d tipForce/d v at w: k_n n n^T + k_t (I - n n^T) and the damping
  /// likewise while touching, zero otherwise.
  void tipJacobians(int i, const Vec2& w, Mat2& stiffness, Mat2& damping) const;

  double time() const { return t_; }
  const Vec3& pose() const { return pose_; }
  const Vec3& velocity() const { return vel_; }
  const ContactState& contact(int i) const { return contact_[check(i)]; }
  bool dropped() const { return drop_time_ >= 0.0; }
  double dropTime() const { return drop_time_; }  ///< [s]; < 0 if not dropped
  /// Kinetic + gravity (0 at y = 0) + normal and tangential spring energy of the tips and
  /// the support [J].
  double energy() const;
  const GraspedObjectConfig& objectConfig() const { return obj_; }
  const FingertipContactConfig& contactConfig() const { return con_; }

 private:
  struct Anchor {
    bool set = false;
    Vec2 local = Vec2::Zero();  // material point on the object surface, object frame
  };
  /// The contact of a tip ball at w, v with the object at (x, v_obj) and anchor a.
  struct Eval {
    bool touching = false;
    Vec2 normal = Vec2::Zero(), point = Vec2::Zero(), tangent = Vec2::Zero();
    double depth = 0.0, fn = 0.0, ft = 0.0, stretch = 0.0;  // stretch: anchor spring [m]
    bool clipped = false;
    Vec2 onTip() const { return fn * normal + ft * tangent; }
  };
  static int check(int i);
  /// R: the rotation of x's angle (computed once per pose).
  Eval evaluate(const Vec2& w, const Vec2& v, const Vec3& x, const Mat2& R, const Vec3& xd, const Anchor& a) const;
  /// Force and torque on the object (about its centre) from both tips, and gravity.
  Vec3 acceleration(const Vec3& x, const Vec3& xd) const;
  void slideAnchors();
  void detectDrop();
  /// The corners' offsets from the centre for the rotation R of the object's angle.
  std::array<Vec2, 4> corners(const Mat2& R) const;
  /// Force (x, y) and torque about the centre from the support on the object at x (R: its
  /// rotation), xd.
  Vec3 supportWrench(const Vec3& x, const Mat2& R, const Vec3& xd) const;
  double lowestCorner(const Vec3& x, const Mat2& R) const;  ///< y of the object's lowest corner [m]

  GraspedObjectConfig obj_;
  FingertipContactConfig con_;
  SupportConfig sup_;
  bool support_present_ = false;
  double support_y_ = 0.0, support_start_y_ = 0.0;
  double inertia_ = 0.0;
  Vec3 pose_ = Vec3::Zero(), vel_ = Vec3::Zero();
  Mat2 R_ = Mat2::Identity();  // rotation of pose_'s angle
  std::array<Vec2, 2> tip_{Vec2::Zero(), Vec2::Zero()}, tip_vel_{Vec2::Zero(), Vec2::Zero()};
  std::array<Anchor, 2> anchor_;
  std::array<ContactState, 2> contact_;
  double t_ = 0.0, last_contact_t_ = 0.0, drop_time_ = -1.0;
  double h_ = 0.0;  // the last step's length [s] (the anchors' slip speed)
};

// ---- the settings tables (core/settings.hpp): the object's and the contact's keys, declared
// once for the dict reader, validate()'s bounds, the grasp sweep and the docs.

inline const settings::Table<GraspedObjectConfig>& graspedObjectSettings() {
  using C = GraspedObjectConfig;
  using namespace settings;
  static const Table<C> t{
      number("side", &C::side, "m", positive(), "edge length of the square (thesis chapter 7: 20 mm)"),
      number("mass", &C::mass, "kg", positive(), "its mass (thesis chapter 7: 20 g)"),
      number("inertia", &C::inertia, "kg m^2", nonNegative(),
             "about its centre; 0 or none: a uniform square m a^2 / 6 (written as the value in use)")
          .noneReadsAs(0.0)
          .writtenAs([](const C& c) { return c.inertiaInUse(); }),
      vec2("gravity", &C::gravity, "m/s^2", anyFinite(), "gravity in the gripper frame (y down)"),
      vec2("push", &C::push, "N", anyFinite(), "a force on the object's centre (gripper frame) over [push_start, push_end)"),
      number("push_start", &C::push_start, "s", anyFinite(), "when the push starts; none: never").noneAt(1e300),
      number("push_end", &C::push_end, "s", anyFinite(), "when it ends; none: to the end of the run").noneAt(1e300),
  };
  return t;
}

inline const settings::Table<FingertipContactConfig>& fingertipContactSettings() {
  using C = FingertipContactConfig;
  using namespace settings;
  static const Table<C> t{
      number("stiffness", &C::stiffness, "N/m", positive(),
             "normal penalty stiffness: a silicone pad on a rigid object, ~0.1 mm per 0.2 N (the load cell pad's)"),
      number("damping", &C::damping, "N s/m", nonNegative(),
             "normal damping: ratio ~0.16 for the 20 g object on one pad (critical: 2 sqrt(k m) = 12.6)"),
      number("friction", &C::friction, "", nonNegative(), "Coulomb mu: silicone on plastic or metal, 0.8-1.2; the thesis assumes no slip"),
      number("tangential_stiffness", &C::tangential_stiffness, "N/m", positive(),
             "the friction anchor's spring: 2/3 of the normal one (Mindlin, incompressible pad)"),
      number("tangential_damping", &C::tangential_damping, "N s/m", nonNegative(), "the anchor's damper: the normal ratio"),
      number("tip_radius", &C::tip_radius, "m", nonNegative(), "fingertip ball radius; 0: point tips (a ball spins freely)"),
  };
  return t;
}

inline const settings::Table<SupportConfig>& supportSettings() {
  using C = SupportConfig;
  using namespace settings;
  static const Table<C> t{
      flag("enabled", &C::enabled, "a support under the object at its start (taken away once the grasp is loaded)"),
      number("stiffness", &C::stiffness, "N/m", positive(), "normal penalty per corner of the object"),
      number("damping", &C::damping, "N s/m", nonNegative(), "normal damping per corner"),
      number("friction", &C::friction, "", nonNegative(), "Coulomb coefficient of the object on the support"),
      number("slip_speed", &C::slip_speed, "m/s", positive(), "the support friction's tanh regularisation speed"),
      number("remove_at", &C::remove_at, "s", nonNegative(),
             "taken away at this time of the rig's clock (inf: when the controller's grasp sequence says)")
          .orInfinity(),
      number("return_at", &C::return_at, "s", nonNegative(), "put back at this time (only with a finite remove_at; inf: never)")
          .orInfinity(),
  };
  return t;
}

}  // namespace softgrip
