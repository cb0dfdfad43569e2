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
