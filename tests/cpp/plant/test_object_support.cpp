// The support under a grasped object (grasped_object.hpp, SupportConfig), driven directly with
// the tips far away: its laws against independent results (the static sink m g / (2 k) on two
// corners, energy balance of a frictionless undamped bounce, the put-back rule).
#include <gtest/gtest.h>

#include <cmath>

#include "softgrip/plant/grasped_object.hpp"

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
