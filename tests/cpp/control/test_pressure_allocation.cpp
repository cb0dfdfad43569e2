#include <gtest/gtest.h>

#include "softgrip/control/pressure_allocation.hpp"

using namespace softgrip;

TEST(PressureAllocation, DividesTorqueByAlphaInsideTheLimits) {
  PressureAllocationT<2> a(Vec2(0.076, 0.062), 2.0);
  const Vec2 p = a.allocate(Vec2(0.038, 0.031));
  EXPECT_DOUBLE_EQ(p[0], 0.5);
  EXPECT_DOUBLE_EQ(p[1], 0.5);
  EXPECT_EQ(a.saturation(0), Saturation::None);
}

TEST(PressureAllocation, ClipsToZeroAndPmaxAndFlagsTheDirection) {
  PressureAllocationT<2> a(Vec2(0.1, 0.1), 1.5);
  const Vec2 p = a.allocate(Vec2(-0.01, 0.5));
  EXPECT_EQ(p[0], 0.0);
  EXPECT_EQ(p[1], 1.5);
  EXPECT_EQ(a.saturation(0), Saturation::Low);
  EXPECT_EQ(a.saturation(1), Saturation::High);
  // More torque on a segment clipped high, less on one clipped low, is blocked.
  EXPECT_TRUE(a.blocks(1, +1.0));
  EXPECT_FALSE(a.blocks(1, -1.0));
  EXPECT_TRUE(a.blocks(0, -1.0));
  EXPECT_FALSE(a.blocks(0, +1.0));
}

TEST(PressureAllocation, RefusesNonPositiveAlphaOrPmax) {
  EXPECT_THROW(PressureAllocationT<2>(Vec2(0.0, 0.1), 2.0), std::invalid_argument);
  EXPECT_THROW(PressureAllocationT<2>(Vec2(0.1, 0.1), 0.0), std::invalid_argument);
}

// The slope limit the rig's supervisor applies (rt/rate_limiter.hpp): |p_k - p_{k-1}| <=
// r dt, and a bound that binds is flagged like a clip, in the direction it held back.
TEST(PressureAllocation, RateLimitBoundsTheSlopeAndFlagsTheDirection) {
  const double r = 20.0, dt = 1e-3;  // bar/s, s: at most 0.02 bar per sample
  PressureAllocationT<2> a(Vec2(0.1, 0.1), 2.0, r);
  Vec2 p = a.allocate(Vec2(0.1, 0.001), dt);    // asks 1 bar and 0.01 bar from 0 bar
  EXPECT_NEAR(p[0], 0.02, 1e-15);
  EXPECT_NEAR(p[1], 0.01, 1e-15);
  EXPECT_EQ(a.saturation(0), Saturation::High);  // below p_max, held back by the slope
  EXPECT_EQ(a.saturation(1), Saturation::None);
  EXPECT_TRUE(a.blocks(0, +1.0));
  p = a.allocate(Vec2(0.1, 0.1), dt);
  EXPECT_NEAR(p[0], 0.04, 1e-15);
  EXPECT_NEAR(p[1], 0.03, 1e-15);
  p = a.allocate(Vec2(0.0, 0.0025), 2 * dt);      // down: 0.04 bar, at most 0.04 bar lower
  EXPECT_NEAR(p[0], 0.0, 1e-15);
  EXPECT_EQ(a.saturation(0), Saturation::None);    // 0 bar reached exactly, not held back
  EXPECT_NEAR(p[1], 0.025, 1e-15);
  p = a.allocate(Vec2(0.1, -0.1), dt);
  EXPECT_EQ(a.saturation(1), Saturation::Low);     // 0.025 - 0.02, not the 0 bar it asked
  EXPECT_NEAR(p[1], 0.005, 1e-15);
  EXPECT_TRUE(a.blocks(1, -1.0));
  a.zero();                                         // after a vent: ramp up from 0 again
  EXPECT_NEAR(a.allocate(Vec2(0.1, 0.1), dt)[0], 0.02, 1e-15);
  EXPECT_THROW(PressureAllocationT<2>(Vec2(0.1, 0.1), 2.0, 0.0), std::invalid_argument);
}
