// softgrip-virtual-rig --gripper's plant (apps/gripper_setup.hpp): it starts holding the
// object in the fingers' contact equilibrium (the grasp the Python grasp_start makes: at
// (1.0, 1.5) bar the object sits at y ~ 82 mm, docs/virtual_rig.md), keeps it while the valves
// hold the start pressures, and drops it when the board vents.
#include <gtest/gtest.h>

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
