// GraspedObject, driven directly with fixed fingertips: each law against an independent
// result (the static sag m g / (2 k_t), free fall, energy balance, the kinematics of a
// friction-limited slide, a brute-force distance to the square).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../heap_allocations.hpp"
#include "softgrip/plant/grasped_object.hpp"

using namespace softgrip;

namespace {

constexpr double kG = 9.81;
constexpr double kH = 5e-4;  // the gripper's sub-step

// Two fixed tips squeezing the default 20 mm square at (0, y0) by `depth` on its side faces.
GraspedObject squeezed(const FingertipContactConfig& c, double depth, double y0) {
  GraspedObject o(GraspedObjectConfig{}, c);
  const double half = 0.5 * GraspedObjectConfig{}.side;
  o.setTip(0, Vec2(half - depth, y0), Vec2::Zero());
  o.setTip(1, Vec2(-half + depth, y0), Vec2::Zero());
  o.reset(Vec3(0.0, y0, 0.0));
  return o;
}

}  // namespace

// Plausible bugs: the friction spring's sign, a regularised (creeping) friction, the anchor
// sliding while it should stick, torque from a symmetric grasp.
TEST(GraspedObject, HeldByTwoFixedTipsSagsByTheStaticPredictionAndStays) {
  FingertipContactConfig c;  // mu = 1, k_t = 1333 N/m
  const double y0 = 0.08, depth = 5e-4;  // f_n = 1 N per tip >> m g / 2 = 0.098 N
  GraspedObject o = squeezed(c, depth, y0);
  const GraspedObjectConfig obj;
  const double sag = obj.mass * kG / (2.0 * c.tangential_stiffness);
  double y_at_4s = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    o.step(kH);
    if (k == 8000) y_at_4s = o.pose()[1];
  }
  EXPECT_NEAR(o.pose()[1] - y0, sag, 1e-9 * sag + 1e-15);
  EXPECT_NEAR(o.pose()[1], y_at_4s, 1e-15);  // no drift over the last second
  EXPECT_NEAR(o.pose()[0], 0.0, 1e-15);
  EXPECT_NEAR(o.pose()[2], 0.0, 1e-15);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(o.contact(i).in_contact);
    EXPECT_FALSE(o.contact(i).sliding);
    EXPECT_EQ(o.contact(i).slip_distance, 0.0);
    EXPECT_NEAR(o.contact(i).normal_force, c.stiffness * depth, 1e-9);
    EXPECT_NEAR(std::abs(o.contact(i).tangential_force), 0.5 * obj.mass * kG, 1e-9);
  }
  EXPECT_FALSE(o.dropped());
}

// Plausible bugs: gravity's sign or frame, a first-order position update (Euler: off by
// g h t / 2), a phantom contact far from the tips.
TEST(GraspedObject, ReleasedObjectFallsAtG) {
  GraspedObject o(GraspedObjectConfig{}, FingertipContactConfig{});
  o.setTip(0, Vec2(0.5, 0.5), Vec2::Zero());  // far away, and far below (the midpoint rule)
  o.setTip(1, Vec2(-0.5, 0.5), Vec2::Zero());
  const Vec3 x0(0.01, 0.02, 0.3), v0(0.1, -0.2, 2.0);
  o.reset(x0, v0);
  const int steps = 600;
  for (int k = 0; k < steps; ++k) o.step(kH);
  const double t = steps * kH;
  EXPECT_NEAR(o.pose()[0], x0[0] + v0[0] * t, 1e-14);
  EXPECT_NEAR(o.pose()[1], x0[1] + v0[1] * t + 0.5 * kG * t * t, 1e-14);
  EXPECT_NEAR(o.pose()[2], x0[2] + v0[2] * t, 1e-13);
  EXPECT_NEAR(o.velocity()[1], v0[1] + kG * t, 1e-13);
  // No contact since the reset: dropped kDropNoContact after it.
  EXPECT_TRUE(o.dropped());
  EXPECT_NEAR(o.dropTime(), GraspedObject::kDropNoContact, 0.5 * kH);
}

namespace {

// The object dropped from 5 mm onto one tip right under its centre (the other far away).
std::vector<double> bounceEnergy(const FingertipContactConfig& c, double h, double duration,
                                 std::vector<double>* flight_energy = nullptr) {
  GraspedObject o(GraspedObjectConfig{}, c);
  const double y_tip = 0.1, half = 0.01;
  o.setTip(0, Vec2(0.0, y_tip), Vec2::Zero());
  o.setTip(1, Vec2(1.0, y_tip), Vec2::Zero());
  o.reset(Vec3(0.0, y_tip - half - 0.005, 0.0));
  std::vector<double> e{o.energy()};
  bool was_touching = false;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) {
    o.step(h);
    e.push_back(o.energy());
    const bool touching = o.contact(0).in_contact;
    if (flight_energy && was_touching && !touching) flight_energy->push_back(o.energy());
    was_touching = touching;
  }
  return e;
}

double maxDeviation(const std::vector<double>& e) {
  double d = 0.0;
  for (double v : e) d = std::max(d, std::abs(v - e.front()));
  return d;
}

}  // namespace

// Plausible bugs: a contact force that is not the gradient of the spring energy (wrong point,
// wrong normal), a non-symplectic update (energy drifts with the bounce count), a first-order
// scheme (the error 4x, not 16x, smaller at h / 4).
TEST(GraspedObject, FrictionlessUndampedBounceConservesEnergyToSecondOrder) {
  FingertipContactConfig c;
  c.damping = c.tangential_damping = c.friction = 0.0;
  const double scale = GraspedObjectConfig{}.mass * kG * 0.005;  // the drop's energy [J]
  const double d1 = maxDeviation(bounceEnergy(c, kH, 1.0));
  const double d4 = maxDeviation(bounceEnergy(c, 0.25 * kH, 1.0));
  EXPECT_LT(d1, 1e-2 * scale);  // measured 0.8 % over ~9 bounces in 1 s: bounded, no drift
  // Order >= 1.5 over two halvings (16x for order 2; measured 13x). Single halvings are
  // irregular (2.6x, 5x): the kink of max(0, k d) at contact entry falls anywhere in a step.
  EXPECT_GT(d1 / d4, 8.0);
}

// Plausible bugs: a damper that feeds energy in (sign), friction doing positive work.
TEST(GraspedObject, DampedBounceOnlyLosesEnergy) {
  FingertipContactConfig c;  // default damping and friction
  std::vector<double> flights;
  const std::vector<double> e = bounceEnergy(c, kH, 1.0, &flights);
  ASSERT_GE(flights.size(), 3u);
  const double start = e.front();
  EXPECT_LT(flights[0], start);
  for (size_t k = 1; k < flights.size(); ++k) EXPECT_LT(flights[k], flights[k - 1]) << "flight " << k;
  // In flight the energy is exactly constant (gravity only), so between two flights it fell.
}

// mu f_n = m g / 4 per tip, half what holding needs: the object slides at g / 2 while the
// tips touch its side faces (a / 2 of travel), then falls freely until it is one side below
// the tips. Plausible bugs: no slip (friction unbounded), slip at the wrong limit, a drop
// detector that fires at the wrong rule.
TEST(GraspedObject, TooLittleFrictionSlidesAndDropsAtThePredictedTime) {
  FingertipContactConfig c;
  c.friction = 0.5;
  const GraspedObjectConfig obj;
  const double fn = 0.25 * obj.mass * kG / c.friction;  // per tip
  const double depth = fn / c.stiffness, y0 = 0.08;
  GraspedObject o = squeezed(c, depth, y0);
  const double a = obj.side, a1 = kG - 2.0 * c.friction * fn / obj.mass;  // = g / 2
  const double t1 = std::sqrt(2.0 * 0.5 * a / a1), v1 = a1 * t1;
  const double t2 = (-v1 + std::sqrt(v1 * v1 + 2.0 * kG * 0.5 * a)) / kG;
  for (int k = 0; k < 1000 && !o.dropped(); ++k) {
    o.step(kH);
    if (k == 40) {  // 20 ms in: sliding at the friction limit
      EXPECT_TRUE(o.contact(0).sliding);
      EXPECT_NEAR(std::abs(o.contact(0).tangential_force), c.friction * fn, 1e-9);
    }
  }
  ASSERT_TRUE(o.dropped());
  // 2 ms: the prediction neglects the stick transient (the object first falls at g until the
  // anchor springs stretch to mu f_n / k_t = 37 um) and the tip's 49 um depth at the corner;
  // measured 1.2 ms early.
  EXPECT_NEAR(o.dropTime(), t1 + t2, 2e-3);
  EXPECT_GT(o.contact(0).slip_distance, 0.5 * a - 2e-4);
}

// Twice the friction holding needs: the first swing of the anchor springs overshoots the
// static m g / 2 per tip by 1 + exp(-pi zeta / sqrt(1 - zeta^2)) = 1.65 (zeta = 0.14 for the
// default k_t, c_t), still below mu f_n = m g: the anchors never slide.
TEST(GraspedObject, EnoughFrictionHoldsWithoutSlip) {
  FingertipContactConfig c;
  c.friction = 0.5;
  const GraspedObjectConfig obj;
  const double fn = 2.0 * 0.5 * obj.mass * kG / c.friction;
  GraspedObject o = squeezed(c, fn / c.stiffness, 0.08);
  for (int k = 0; k < 4000; ++k) o.step(kH);
  EXPECT_FALSE(o.dropped());
  EXPECT_EQ(o.contact(0).slip_distance, 0.0);
  EXPECT_EQ(o.contact(1).slip_distance, 0.0);
  EXPECT_NEAR(o.velocity()[1], 0.0, 1e-9);
}

// Pinned by two fixed sticking tips at the side faces' centres (no gravity, no damping), the
// object rocks at omega^2 = k_theta / I with k_theta = 2 (a/2 - d) (f_n + k_t a/2): per tip the
// turned normal force gives f_n (a/2 - d) theta of restoring torque and the anchor spring,
// stretched by (a/2 - d) theta at lever a/2, k_t (a/2) (a/2 - d) theta. Plausible bugs: a
// torque or tangent sign (rocking would grow, or the frequency be off), anchors not moving
// with the object, the wrong inertia.
TEST(GraspedObject, PinnedObjectRocksAtTheAnalyticFrequencyAndKeepsItsEnergy) {
  FingertipContactConfig c;
  c.damping = c.tangential_damping = 0.0;
  c.friction = 100.0;  // always sticks
  GraspedObjectConfig obj;
  obj.gravity = Vec2::Zero();
  const double depth = 5e-4, half = 0.5 * obj.side, fn = c.stiffness * depth;
  GraspedObject o(obj, c);
  o.setTip(0, Vec2(half - depth, 0.0), Vec2::Zero());
  o.setTip(1, Vec2(-half + depth, 0.0), Vec2::Zero());
  o.reset(Vec3::Zero(), Vec3(0.0, 0.0, 0.05));  // anchors at the face centres; a 0.05 rad/s kick
  const double k_theta = 2.0 * (half - depth) * (fn + c.tangential_stiffness * half);
  const double omega = std::sqrt(k_theta / obj.inertiaInUse());
  // the period from the angle's upward zero crossings
  const double h = 1e-5, e0 = o.energy();
  double prev = o.pose()[2], first = -1.0, last = -1.0, e_dev = 0.0;
  int crossings = 0;
  for (int k = 1; k <= 20000; ++k) {  // 0.2 s, ~14 periods
    o.step(h);
    const double th = o.pose()[2];
    if (prev < 0.0 && th >= 0.0) {
      const double tc = (k - 1) * h + h * (-prev) / (th - prev);
      if (first < 0.0) first = tc;
      last = tc;
      ++crossings;
    }
    prev = th;
    e_dev = std::max(e_dev, std::abs(o.energy() - e0));
  }
  ASSERT_GE(crossings, 10);
  const double period = (last - first) / (crossings - 1);
  EXPECT_NEAR(period * omega / (2.0 * M_PI), 1.0, 2e-3);  // small-angle, Verlet (omega h)^2/24 ~ 1e-6
  EXPECT_LT(e_dev, 1e-4 * e0);
  EXPECT_NEAR(o.pose()[0], 0.0, 1e-12);  // the two tips' forces cancel: pure rotation
  EXPECT_EQ(o.contact(0).slip_distance, 0.0);
}

// The distance to the square against a brute-force minimum over its boundary points.
TEST(GraspedObject, ContactDepthAndNormalMatchBruteForceDistance) {
  FingertipContactConfig c;
  c.tip_radius = 0.004;
  c.friction = 0.0;
  c.damping = 0.0;
  GraspedObject o(GraspedObjectConfig{}, c);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int touching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 pose(0.01 * u(rng), 0.05 + 0.01 * u(rng), 3.0 * u(rng));
    const Vec2 w = pose.head<2>() + 0.016 * Vec2(u(rng), u(rng));
    o.setTip(0, w, Vec2::Zero());
    o.setTip(1, Vec2(1.0, 1.0), Vec2::Zero());
    o.reset(pose);
    // brute force: boundary points of the square, 4 x 4000 of them, and inside/outside
    const double half = 0.01, cs = std::cos(pose[2]), sn = std::sin(pose[2]);
    const Vec2 p(cs * (w.x() - pose[0]) + sn * (w.y() - pose[1]), -sn * (w.x() - pose[0]) + cs * (w.y() - pose[1]));
    double dmin = 1e9;
    for (int k = 0; k <= 4000; ++k) {
      const double s = -half + 2.0 * half * k / 4000.0;
      for (const Vec2& b : {Vec2(s, half), Vec2(s, -half), Vec2(half, s), Vec2(-half, s)})
        dmin = std::min(dmin, (p - b).norm());
    }
    const bool inside = std::abs(p.x()) < half && std::abs(p.y()) < half;
    const double sdf = inside ? -dmin : dmin;
    const ContactState& st = o.contact(0);
    if (c.tip_radius - sdf > 1e-5) {
      ++touching;
      ASSERT_TRUE(st.in_contact) << trial;
      EXPECT_NEAR(st.depth, c.tip_radius - sdf, 1e-5) << trial;
      EXPECT_NEAR(st.normal_force, c.stiffness * st.depth, 1e-12);
      // the force pushes the tip away from the object: along w - point outside, and
      // (w - point) . normal has the sign of sdf
      EXPECT_NEAR(st.normal.norm(), 1.0, 1e-12);
      EXPECT_NEAR((w - st.point).dot(st.normal), sdf, 1e-5) << trial;
    } else if (c.tip_radius - sdf < -1e-5) {
      EXPECT_FALSE(st.in_contact) << trial;
    }
  }
  EXPECT_GT(touching, 50);
}

TEST(GraspedObject, BadConfigIsRefusedNamingTheKey) {
  auto message = [](GraspedObjectConfig o, FingertipContactConfig c) -> std::string {
    try {
      GraspedObject x(o, c);
    } catch (const InvalidRigConfig& e) {
      return e.what();
    }
    return "";
  };
  GraspedObjectConfig o;
  o.mass = -1.0;
  EXPECT_NE(message(o, {}).find("object.mass"), std::string::npos);
  o = {};
  o.side = 0.0;
  EXPECT_NE(message(o, {}).find("object.side"), std::string::npos);
  FingertipContactConfig c;
  c.friction = std::nan("");
  EXPECT_NE(message({}, c).find("contact.friction"), std::string::npos);
  c = {};
  c.tangential_stiffness = 0.0;
  EXPECT_NE(message({}, c).find("contact.tangential_stiffness"), std::string::npos);
}

TEST(GraspedObject, StepDoesNotAllocate) {
  GraspedObject o = squeezed(FingertipContactConfig{}, 5e-4, 0.08);
  EXPECT_EQ(test::heapAllocationsDuring([&] {
              for (int k = 0; k < 100; ++k) o.step(kH);
            }),
            0);
}

// A push on the object (object.push over [push_start, push_end)) beyond what the pads' friction
// carries: the pads stick before it, slide during it at the object's own speed (the tips are
// fixed, so the anchor slides on the object as fast as the object moves past them: the truth
// signal slip_speed against the object's own displacement per step), and stick again once the object, slowed by
// the friction left over, stands. Plausible bugs: the push applied outside its window or in the
// wrong frame, slip_speed per period instead of per step, left set once the pad sticks again.
TEST(GraspedObject, APushBeyondTheFrictionSlidesThePadsOnlyWhileTheObjectMoves) {
  FingertipContactConfig c;
  c.friction = 0.5;
  GraspedObjectConfig obj;
  const double fn = 2.0 * 0.5 * obj.mass * kG / c.friction;  // 2 mu fn = 2 m g
  obj.push = Vec2(0.0, 2.0 * obj.mass * kG);                   // 3 m g down in all: a = g
  obj.push_start = 0.5;
  obj.push_end = 0.52;
  GraspedObject o(obj, c);
  const double half = 0.5 * obj.side, depth = fn / c.stiffness, y0 = 0.08;
  o.setTip(0, Vec2(half - depth, y0), Vec2::Zero());
  o.setTip(1, Vec2(-half + depth, y0), Vec2::Zero());
  o.reset(Vec3(0.0, y0, 0.0));
  double first_slide = -1.0, last_slide = -1.0, y_push = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    if (std::abs(o.time() - obj.push_start) < 0.5 * kH) y_push = o.pose()[1];
    const double y_before = o.pose()[1];
    o.step(kH);
    const double moved = (o.pose()[1] - y_before) / kH;  // the object's mean speed over the step
    const double t = o.time();
    if (o.contact(0).sliding && first_slide < 0.0) first_slide = t;
    if (o.contact(0).sliding) last_slide = t;
    EXPECT_EQ(o.contact(0).sliding, o.contact(0).slip_speed > 0.0) << t;
    if (t > 0.505 && t < 0.52) {  // past the stick transient, at the friction limit
      ASSERT_TRUE(o.contact(0).sliding) << t;
      EXPECT_NEAR(o.contact(0).slip_speed, std::abs(moved), 0.01 * std::abs(moved) + 1e-5) << t;
      EXPECT_NEAR(std::abs(o.contact(0).tangential_force), c.friction * fn, 1e-9);
    }
  }
  EXPECT_GE(first_slide, obj.push_start);
  EXPECT_LT(first_slide, obj.push_start + 0.005);  // 37 um of anchor stretch at g: ~3 ms
  // after the push: v = g 20 ms, slowed at g by the friction left over: stands ~20 ms later
  EXPECT_NEAR(last_slide, obj.push_end + 0.02, 0.005);
  EXPECT_EQ(o.contact(0).slip_speed, 0.0);
  EXPECT_NEAR(o.velocity()[1], 0.0, 1e-3);
  EXPECT_FALSE(o.dropped());
  // the anchor slid as far as the object moved past the fixed tips, but for the change of the
  // anchor spring's stretch (at most mu f_n / k_t = 74 um); and a few mm, not a drop
  const double limit = c.friction * fn / c.tangential_stiffness;
  EXPECT_NEAR(o.contact(0).slip_distance, o.pose()[1] - y_push, limit);
  EXPECT_GT(o.contact(0).slip_distance, 1e-3);
}
