// The support under a grasped object (grasped_object.hpp, SupportConfig), driven directly with
// the tips far away: its laws against independent results (the static sink m g / (2 k) on two
// corners, energy balance of a frictionless undamped bounce, the put-back rule).
#include <gtest/gtest.h>

#include <cmath>

#include "softgrip/plant/grasped_object.hpp"
#include "softgrip/plant/gripper_rig.hpp"

using namespace softgrip;

namespace {

constexpr double kG = 9.81;
constexpr double kH = 2.5e-4;  // the gripper's sub-step with the object

GraspedObject onSupport(SupportConfig s, double y0 = 0.08, double angle = 0.0) {
  s.enabled = true;
  GraspedObject o(GraspedObjectConfig{}, FingertipContactConfig{}, s);
  o.setTip(0, Vec2(1.0, y0), Vec2::Zero());  // both tips far to the sides: only the support touches
  o.setTip(1, Vec2(-1.0, y0), Vec2::Zero());
  o.reset(Vec3(0.0, y0, angle));
  return o;
}

}  // namespace

// Plausible bugs: the support pulling, the wrong sign of its push (y points down), one corner
// instead of two carrying, the no-contact drop rule firing while the object sits on it.
TEST(ObjectSupport, ObjectRestsAtTheStaticSinkAndIsNotDropped) {
  SupportConfig s;
  GraspedObject o = onSupport(s);
  const GraspedObjectConfig obj;
  for (int k = 0; k < 8000; ++k) o.step(kH);  // 2 s
  const double sink = obj.mass * kG / (2.0 * s.stiffness);  // two bottom corners in parallel
  EXPECT_NEAR(o.pose()[1] - 0.08, sink, 1e-3 * sink);
  EXPECT_NEAR(o.supportForce(), obj.mass * kG, 1e-6);
  EXPECT_FALSE(o.dropped());
  EXPECT_NEAR(o.pose()[0], 0.0, 1e-12);
  EXPECT_NEAR(o.pose()[2], 0.0, 1e-9);
}

// Plausible bugs: a support that stays after it is taken away, a drop rule that never fires.
TEST(ObjectSupport, TakenAwayTheObjectFallsAndIsDropped) {
  GraspedObject o = onSupport(SupportConfig{});
  o.setSupport(false);
  EXPECT_FALSE(o.supportPresent());
  EXPECT_TRUE(std::isinf(o.supportHeight()));
  const double t = 0.1;
  for (int k = 0; k < int(t / kH); ++k) o.step(kH);
  EXPECT_NEAR(o.pose()[1] - 0.08, 0.5 * kG * t * t, 1e-6);  // free fall from rest
  EXPECT_TRUE(o.dropped());
}

// Plausible bugs: energy missing the support's spring, an integrator that gains energy on the
// penalty, friction acting at zero friction.
// Velocity Verlet is second order: halving the step quarters the energy error.
TEST(ObjectSupport, FrictionlessUndampedBounceKeepsItsEnergy) {
  SupportConfig s;
  s.damping = 0.0;
  s.friction = 0.0;
  auto worstDrift = [&](double h) {
    GraspedObject o = onSupport(s, 0.08, 0.3);  // its support at the tilted object's lowest corner
    o.reset(Vec3(0.0, 0.075, 0.3), Vec3(0.01, 0.0, 1.0));  // 5 mm above it, spinning: it lands on a corner and rocks
    const double e0 = o.energy();
    double worst = 0.0;
    for (int k = 0; k < int(std::lround(2.0 / h)); ++k) {
      o.step(h);
      worst = std::max(worst, std::abs(o.energy() - e0));
    }
    return worst;
  };
  const double coarse = worstDrift(kH), fine = worstDrift(0.5 * kH);
  const GraspedObjectConfig obj;
  EXPECT_LT(coarse, 1e-2 * obj.mass * kG * 0.005);  // 1 % of the energy of the 5 mm fall
  EXPECT_GT(coarse / fine, 3.0) << coarse << " " << fine;
}

// Plausible bugs: the support appearing inside the object when put back, or above its start.
TEST(ObjectSupport, PutBackComesUpUnderTheObjectNeverIntoIt) {
  GraspedObject o = onSupport(SupportConfig{});
  const double start = o.supportHeight();
  o.setSupport(false);
  for (int k = 0; k < 200; ++k) o.step(kH);  // fall 2.5 mm... below the start height
  const double bottom = o.pose()[1] + 0.5 * GraspedObjectConfig{}.side;
  o.setSupport(true);
  EXPECT_DOUBLE_EQ(o.supportHeight(), bottom);
  EXPECT_GT(o.supportHeight(), start);
  // lifted 5 mm by two squeezing tips, the object gets its support back at the start height
  SupportConfig s;
  s.enabled = true;
  GraspedObject high(GraspedObjectConfig{}, FingertipContactConfig{}, s);
  const double half = 0.5 * GraspedObjectConfig{}.side, depth = 5e-4;
  high.setTip(0, Vec2(half - depth, 0.08), Vec2::Zero());
  high.setTip(1, Vec2(-half + depth, 0.08), Vec2::Zero());
  high.reset(Vec3(0.0, 0.08, 0.0));
  high.setSupport(false);
  const int n = 2000;
  for (int k = 1; k <= n; ++k) {
    const double y = 0.08 - 0.005 * k / n, v = -0.005 / (n * kH);
    high.setTip(0, Vec2(half - depth, y), Vec2(0.0, v));
    high.setTip(1, Vec2(-half + depth, y), Vec2(0.0, v));
    high.step(kH);
  }
  ASSERT_LT(high.pose()[1], 0.0755);
  high.setSupport(true);
  EXPECT_DOUBLE_EQ(high.supportHeight(), 0.08 + half);
  EXPECT_NEAR(high.supportForce(), 0.0, 0.0);
}

TEST(ObjectSupport, BadConfigIsRefusedNamingTheKey) {
  SupportConfig s;
  s.friction = -1.0;
  try {
    GraspedObject o(GraspedObjectConfig{}, FingertipContactConfig{}, s);
    FAIL() << "a negative support friction was accepted";
  } catch (const InvalidRigConfig& e) {
    EXPECT_NE(std::string(e.what()).find("support.friction"), std::string::npos) << e.what();
  }
}

// A scheduled support (SupportConfig::remove_at, return_at) in the gripper: present before
// remove_at, gone from it, back from return_at, on the rig's clock and nobody's word.
// Plausible bugs: the schedule one period late or early, a support that never comes back, a
// runner's setSupport overriding the schedule, a put-back into the fallen object.
TEST(ObjectSupport, AScheduledSupportGoesAndComesBackOnTheRigsClock) {
  GripperRigConfig cfg;
  cfg.finger[0].flex_noise = cfg.finger[0].pressure_noise = 0.0;
  cfg.finger[1] = cfg.finger[0];
  cfg.support.enabled = true;
  cfg.support.remove_at = 0.050;
  cfg.support.return_at = 0.120;
  GripperRig g(FingerModelT<2>::thesis(), FingerModelT<2>::thesis(), cfg);
  g.reset(Vec<4>::Zero());  // straight fingers, tips 200 mm apart: only the support holds the object
  const double start_y = g.objectPose()[1];
  const double T = cfg.finger[0].period();
  for (int k = 0; k < 200; ++k) {
    const double t = g.time();
    const bool want = t < cfg.support.remove_at - 1e-12 || t >= cfg.support.return_at - 1e-12;
    g.setSupport(!want);  // a runner's word is ignored by a scheduled support
    g.advance();
    ASSERT_EQ(g.supportPresent(), want) << "t = " << t;
    ASSERT_NEAR(g.time(), (k + 1) * T, 1e-12);
  }
  // It fell for 70 ms (about g t^2 / 2 = 24 mm): the support came back under it, not into it.
  const double fell = g.objectPose()[1] - start_y;
  EXPECT_GT(fell, 0.5 * 0.5 * kG * 0.07 * 0.07);
  EXPECT_NEAR(g.object().supportHeight() - g.objectPose()[1], 0.5 * cfg.object.side, 2e-3);
}

TEST(ObjectSupport, AScheduleThatReturnsBeforeItGoesIsRefusedByName) {
  SupportConfig s;
  s.enabled = true;
  s.remove_at = 2.0;
  s.return_at = 1.0;
  try {
    s.validate();
    FAIL() << "a return before the removal was accepted";
  } catch (const InvalidRigConfig& e) {
    EXPECT_EQ(e.key(), "support.return_at");
  }
}
