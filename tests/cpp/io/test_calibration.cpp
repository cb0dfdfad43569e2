// Calibration maps and their validation messages (each names the offending key).
#include <gtest/gtest.h>

#include <stdexcept>

#include "softgrip/io/calibration.hpp"

using namespace softgrip::io;

static SegmentCalibration good() {
  SegmentCalibration s;
  s.flex = {0, 2048, 0.001, -1.0, 3.0};
  s.pressure = {0, 400, 0.0005, -0.2, 2.5};
  s.valve = {0, 0, 1365, 4095};
  s.p_max_bar = 2.0;
  return s;
}

static std::string errorOf(const SegmentCalibration& s) {
  try {
    validate(s, "segment[2]");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Calibration, CountsToUnitsIsTheInverseOfUnitsToCounts) {
  const SegmentCalibration s = good();
  for (int c = 0; c < 4096; c += 7) {
    EXPECT_EQ(s.flex.toCounts(s.flex.toUnits(static_cast<std::uint16_t>(c))), c);
    EXPECT_EQ(s.pressure.toCounts(s.pressure.toUnits(static_cast<std::uint16_t>(c))), c);
  }
  EXPECT_NEAR(s.flex.toUnits(3048), 1.0, 1e-12);  // (3048 - 2048) * 0.001 rad
  EXPECT_NEAR(s.pressure.toUnits(2400), 1.0, 1e-12);
}

TEST(Calibration, ValveCountsAreRoundedAndSaturated) {
  const SegmentCalibration s = good();
  EXPECT_EQ(s.valve.toCounts(1.0), 1365);
  EXPECT_EQ(s.valve.toCounts(-1.0), 0);
  EXPECT_EQ(s.valve.toCounts(NAN), 0);
  EXPECT_EQ(s.valve.toCounts(10.0), 4095);
}

TEST(Calibration, ValidateNamesTheKey) {
  EXPECT_EQ(errorOf(good()), "");
  auto s = good();
  s.flex.per_count = 0;
  EXPECT_EQ(errorOf(s), "segment[2].flex.rad_per_count: must be finite and non-zero");
  s = good();
  s.pressure.channel = 16;
  EXPECT_EQ(errorOf(s), "segment[2].pressure_channel: must be a channel index in 0..15");
  s = good();
  s.valve.counts_per_bar = -1;
  EXPECT_EQ(errorOf(s), "segment[2].valve.counts_per_bar: must be finite and > 0");
  s = good();
  s.p_max_bar = 5.0;  // 5 bar * 1365 > 4095
  EXPECT_EQ(errorOf(s), "segment[2].p_max_bar: exceeds what the valve can be commanded (valve.max_counts)");
  s = good();
  s.pressure.min = 3.0;
  EXPECT_NE(errorOf(s).find("segment[2].pressure.min_bar"), std::string::npos);
  // a commandable pressure must not read as a sensor fault
  s = good();
  s.pressure.max = 2.0;  // == p_max
  EXPECT_EQ(errorOf(s).rfind("segment[2].p_max_bar: must be below pressure.max_bar (2.0", 0), 0u) << errorOf(s);
}
