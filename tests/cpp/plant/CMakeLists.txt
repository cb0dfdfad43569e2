softgrip_gtest(test_plant
  SOURCES test_virtual_rig.cpp
  DEPS softgrip_plant)
