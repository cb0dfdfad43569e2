// The [gripper] section of the rig config (examples/gripper.toml): finger 2's segments land in
// the loop's segments 3 and 4, the gripper keys are read with their units, and bad values,
// unknown keys and shared channels are refused naming file, line and key.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "config_edit.hpp"
#include "rig_config.hpp"

using namespace softgrip::apps;

namespace {
using softgrip::apps::test::readFile;
const std::string kGripper = std::string(SOFTGRIP_EXAMPLES_DIR) + "/gripper.toml";
const std::string kFinger = std::string(SOFTGRIP_EXAMPLES_DIR) + "/rig.toml";

// Loads the gripper example with one regex replacement; the error message ("" if none).
std::string errorWith(const std::string& pattern, const std::string& replacement) {
  return softgrip::apps::test::configErrorWith(kGripper, pattern, replacement, "_gripper.toml");
}
}  // namespace

TEST(GripperConfig, ExampleLoadsFinger2OntoSegments3And4) {
  const RigConfig c = loadRigConfig(kGripper);
  ASSERT_TRUE(c.gripper.present);
  EXPECT_DOUBLE_EQ(c.gripper.base_separation, 0.2);
  EXPECT_EQ(c.gripper.controller, "shaped-locked");
  EXPECT_EQ(c.gripper.reference, "thesis-7");
  EXPECT_TRUE(c.gripper.object);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(c.loop.segment[i].flex.channel, i);
    EXPECT_EQ(c.loop.segment[i].pressure.channel, i);
    EXPECT_EQ(c.loop.segment[i].valve.channel, i);
    EXPECT_DOUBLE_EQ(c.loop.segment[i].p_max_bar, 2.0);
  }
  // the single-finger example has no gripper
  EXPECT_FALSE(loadRigConfig(kFinger).gripper.present);
}

TEST(GripperConfig, KeysAreReadWithTheirUnits) {
  std::string text = readFile(kGripper);
  text = std::regex_replace(text, std::regex("base_separation_mm = 200"), "base_separation_mm = 150");
  text = std::regex_replace(text, std::regex("object = true"), "object = false");
  text = std::regex_replace(text, std::regex(R"(q0_finger2_rad = \[0.0, 0.0\])"), "q0_finger2_rad = [0.25, -0.5]");
  const std::string path = ::testing::TempDir() + "gripper_keys.toml";
  std::ofstream(path) << text;
  const RigConfig c = loadRigConfig(path);
  EXPECT_DOUBLE_EQ(c.gripper.base_separation, 0.15);
  EXPECT_FALSE(c.gripper.object);
  EXPECT_DOUBLE_EQ(c.gripper.q0_finger2[0], 0.25);
  EXPECT_DOUBLE_EQ(c.gripper.q0_finger2[1], -0.5);
}

TEST(GripperConfig, UnknownKeysAreRefusedWithFileLineAndKey) {
  const std::string e = errorWith("object = true", "object = true\nobjekt = true");
  EXPECT_NE(e.find("gripper.objekt: unknown key"), std::string::npos) << e;
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(_gripper\.toml:\d+:\d+: gripper\.objekt: unknown key)"))) << e;
  // inside finger 2's segment tables too
  const std::string s = errorWith(R"(name = "finger 2 lower")", "name = \"finger 2 lower\"\nflex_chanel = 3");
  EXPECT_TRUE(std::regex_search(s, std::regex(R"(:\d+:\d+: gripper\.segment\[2\]\.flex_chanel: unknown key)"))) << s;
}

TEST(GripperConfig, BadValuesAreRefusedByKey) {
  EXPECT_NE(errorWith("base_separation_mm = 200", "base_separation_mm = 0").find("gripper.base_separation_mm: must be in"),
            std::string::npos);
  EXPECT_NE(errorWith("controller = \"shaped-locked\"", "controller = \"adaptive\"").find("gripper.controller: must be one of"),
            std::string::npos);
  EXPECT_NE(errorWith("object = true", "object = 1").find("gripper.object: expected true or false"), std::string::npos);
  // finger 2's calibration is checked like finger 1's, under its own key
  const std::string cal = errorWith("flex_channel = 3", "flex_channel = 16");
  EXPECT_NE(cal.find("gripper.segment[2].flex_channel: must be in [0, 15]"), std::string::npos) << cal;
}

TEST(GripperConfig, Finger2NeedsItsOwnChannelsAndTwoSegments) {
  // finger 2's lower segment on finger 1's flex sensor
  const std::string e = errorWith("flex_channel = 3", "flex_channel = 1");
  EXPECT_NE(e.find("gripper.segment[2].flex_channel: 1 is already segment[2]'s"), std::string::npos) << e;
  const std::string v = errorWith("valve_channel = 3", "valve_channel = 2");
  EXPECT_NE(v.find("gripper.segment[2].valve_channel: 2 is already gripper.segment[1]'s"), std::string::npos) << v;
  // one [[gripper.segment]] table only
  std::string text = readFile(kGripper);
  text = text.substr(0, text.rfind("[[gripper.segment]]"));
  const std::string path = ::testing::TempDir() + "gripper_one_segment.toml";
  std::ofstream(path) << text;
  try {
    loadRigConfig(path);
    ADD_FAILURE() << "one finger-2 segment accepted";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("gripper.segment: expected exactly 2 [[gripper.segment]] tables, got 1"),
              std::string::npos)
        << err.what();
  }
}

// The slope_limited preset is virtual_rig with its task feedback and shaped adaptation
// scaled by the same factor (the loops keep their ratios), the grip-force law on and capped,
// and the controller's slope taken from [safety] (checked on the rig setup's gains elsewhere).
TEST(GripperConfig, SlopeLimitedPresetIsTheVirtualRigPresetScaledDown) {
  std::string text = readFile(kGripper);
  text = std::regex_replace(text, std::regex(R"(preset = "virtual_rig" )"), "preset = \"slope_limited\" ");
  for (const char* key : {"lambda_1", "kv_L", "k_E", "kd_E", "lambda_2"})
    text = std::regex_replace(text, std::regex(std::string("\n") + key + " = [^\n]*"), "\n");
  const std::string path = ::testing::TempDir() + "gripper_slope_limited.toml";
  std::ofstream(path) << text;
  const softgrip::ShapedLockedGains g = loadRigConfig(path).gripper.gains;
  const softgrip::ShapedLockedGains v = softgrip::shapedLockedVirtualRigGains();
  const double s = g.kp_L / v.kp_L;
  EXPECT_GT(s, 0.0);
  EXPECT_LT(s, 1.0);
  EXPECT_DOUBLE_EQ(g.kv_L / v.kv_L, s);
  EXPECT_DOUBLE_EQ(g.k_E / v.k_E, s);
  EXPECT_DOUBLE_EQ(g.kd_E / v.kd_E, s);
  EXPECT_DOUBLE_EQ(g.Gamma_Ed / v.Gamma_Ed, s);
  EXPECT_DOUBLE_EQ(g.lambda_1, v.lambda_1);
  EXPECT_DOUBLE_EQ(g.Gamma_Ld, v.Gamma_Ld);
  EXPECT_TRUE(g.regulate_squeeze);
  EXPECT_DOUBLE_EQ(g.grip_force_max, 0.8);
  EXPECT_TRUE(g.pressure_lead);
  // an unknown preset names every known one
  const std::string e = errorWith("preset = \"virtual_rig\"", "preset = \"slope-limited\"");
  for (const std::string& name : softgrip::shapedLockedPresetNames())
    EXPECT_NE(e.find(name), std::string::npos) << e;
}

TEST(GripperConfig, ShapedLockedGainsOverTheirPreset) {
  const RigConfig c = loadRigConfig(kGripper);
  EXPECT_EQ(c.gripper.preset, "virtual_rig");
  const softgrip::ShapedLockedGains d = softgrip::shapedLockedVirtualRigGains();  // the example's preset
  EXPECT_DOUBLE_EQ(c.gripper.gains.kp_L, d.kp_L);  // not in the example: the preset's
  // the preset's valve-lag lead and sensor-lag correction arrive as they are
  EXPECT_TRUE(c.gripper.gains.pressure_lead);
  EXPECT_DOUBLE_EQ(c.gripper.gains.valve_lag, 0.03);
  EXPECT_DOUBLE_EQ(c.gripper.gains.valve_lag_segment2, 0.05);
  EXPECT_DOUBLE_EQ(c.gripper.gains.pressure_loop_time, d.pressure_loop_time);
  EXPECT_DOUBLE_EQ(c.gripper.gains.sensor_lag, d.sensor_lag);
  EXPECT_DOUBLE_EQ(c.gripper.gains.lambda_1, 6.0);
  EXPECT_DOUBLE_EQ(c.gripper.gains.k_E, 4.0);
  EXPECT_DOUBLE_EQ(c.gripper.gains.gripping_stiffness, 30.7);
  EXPECT_TRUE(c.gripper.gains.gripping_feedforward);
  // the thesis preset is Tables 6.1, 6.2 under the example's overrides
  std::string text = readFile(kGripper);
  text = std::regex_replace(text, std::regex(R"(preset = "virtual_rig" )"), "preset = \"thesis\" ");
  const std::string path = ::testing::TempDir() + "gripper_thesis.toml";
  std::ofstream(path) << text;
  const RigConfig t = loadRigConfig(path);
  EXPECT_DOUBLE_EQ(t.gripper.gains.kp_L, softgrip::shapedLockedThesisGains().kp_L);
  EXPECT_DOUBLE_EQ(t.gripper.gains.lambda_1, 6.0);
  EXPECT_FALSE(t.gripper.gains.pressure_lead);
  // the lead's keys, in their units (ms)
  std::string lead = readFile(kGripper);
  lead = std::regex_replace(lead, std::regex(R"(kv_L = 1.5)"), "kv_L = 1.5\nvalve_lag_ms = 40\nvalve_lag_segment2_ms = 60\npressure_loop_time_ms = 2\nsensor_lag_ms = 5\npressure_lead = false");
  const std::string lead_path = ::testing::TempDir() + "gripper_lead.toml";
  std::ofstream(lead_path) << lead;
  const RigConfig l = loadRigConfig(lead_path);
  EXPECT_DOUBLE_EQ(l.gripper.gains.valve_lag, 0.04);
  EXPECT_DOUBLE_EQ(l.gripper.gains.valve_lag_segment2, 0.06);
  EXPECT_DOUBLE_EQ(l.gripper.gains.pressure_loop_time, 0.002);
  EXPECT_DOUBLE_EQ(l.gripper.gains.sensor_lag, 0.005);
  EXPECT_FALSE(l.gripper.gains.pressure_lead);
  const std::string e = errorWith("kv_L = 1.5", "kv_L = 1.5\nkv_l = 2");
  EXPECT_TRUE(std::regex_search(e, std::regex(R"(:\d+:\d+: gripper\.shaped_locked\.kv_l: unknown key)"))) << e;
  EXPECT_NE(errorWith("kv_L = 1.5", "kv_L = -1").find("gripper.shaped_locked.kv_L: -1 N s/m must be >= 0 N s/m"), std::string::npos);
}
