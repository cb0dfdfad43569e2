// softgrip-virtual-rig --gripper's plant (apps/gripper_setup.hpp): it starts holding the
// object in the fingers' contact equilibrium (the grasp the Python grasp_start makes: at
// (1.0, 1.5) bar the object sits at y ~ 82 mm, docs/virtual_rig.md), keeps it while the valves
// hold the start pressures, and drops it when the board vents.
#include <gtest/gtest.h>

#include <cmath>

#include "gripper_setup.hpp"

using namespace softgrip;
using namespace softgrip::apps;

namespace {
const std::string kGripper = std::string(SOFTGRIP_EXAMPLES_DIR) + "/gripper.toml";
}

TEST(GripperRigPlant, StartsHoldingTheObjectAndKeepsItAtTheStartPressures) {
  const RigConfig c = loadRigConfig(kGripper);
  GripperRigPlant plant(c);
  ASSERT_EQ(plant.segments(), 4);
  const Vec3 start = plant.rig().objectPose();
  EXPECT_NEAR(start[0], 0.0, 1e-9);  // symmetric fingers: centred
  EXPECT_NEAR(start[1], 0.082, 0.002);
  const double hold[4] = {1.0, 1.5, 1.0, 1.5};
  plant.setCommand(hold);
  for (int k = 0; k < 2000; ++k) plant.advance(1e-3);
  EXPECT_FALSE(plant.rig().dropped());
  const Vec3 held = plant.rig().objectPose();
  // it sags by the contacts' compliance only (m g / (2 k_t) ~ 0.07 mm, plus the fingers' give)
  EXPECT_NEAR(held[0], start[0], 1e-3);
  EXPECT_NEAR(held[1], start[1], 3e-3);
  double q[4], p[4];
  plant.read(q, p);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(p[i], hold[i], 0.05) << "segment " << i + 1;
  // the board vents: the fingers open and the object falls
  plant.vent();
  for (int k = 0; k < 1000; ++k) plant.advance(1e-3);
  EXPECT_TRUE(plant.rig().dropped());
  EXPECT_LT(plant.rig().chamberPressure().maxCoeff(), 0.05);
}

TEST(GraspReferenceSpec, ThesisAndSineByNameAgainstTheirFormulas) {
  const auto thesis = makeGraspReference("thesis-7");
  for (double t : {0.0, 0.3, 1.7}) {
    const GripperReference r = thesis->at(t);
    // chapter 7 as printed: x_L = (10 + 10 sin 3t, 81 - 17 sin 3t) mm, x_E = (20, 0) mm
    EXPECT_NEAR(r.xL.x(), 0.010 + 0.010 * std::sin(3 * t), 1e-12);
    EXPECT_NEAR(r.xL.y(), 0.081 - 0.017 * std::sin(3 * t), 1e-12);
    EXPECT_NEAR(r.dxL.y(), -0.051 * std::cos(3 * t), 1e-12);
    EXPECT_NEAR(r.ddxL.x(), -0.090 * std::sin(3 * t), 1e-12);
    EXPECT_NEAR(r.xE.x(), 0.020, 1e-15);
    EXPECT_NEAR(r.xE.y(), 0.0, 1e-15);
    EXPECT_EQ(r.dxE, Vec2::Zero());
  }
  const GripperReference s = makeGraspReference("sine:0.001,0.08,0.002,-0.003,2,0.021,0.001")->at(0.4);
  EXPECT_NEAR(s.xL.x(), 0.001 + 0.002 * std::sin(0.8), 1e-12);
  EXPECT_NEAR(s.xL.y(), 0.08 - 0.003 * std::sin(0.8), 1e-12);
  EXPECT_NEAR(s.xE.x(), 0.021, 1e-15);
  EXPECT_NEAR(s.xE.y(), 0.001, 1e-15);
  auto error = [](const std::string& spec) {
    try {
      makeGraspReference(spec);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("sine:1,2,3").find("expected sine:CX,CY,AX,AY,OMEGA,EX,EY"), std::string::npos);
  EXPECT_NE(error("sine:1,2,3,x,5,6,7").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(error("thesis-6").find("expected thesis-7 or sine:"), std::string::npos);
}
