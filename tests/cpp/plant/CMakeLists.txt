softgrip_gtest(test_plant
  SOURCES test_virtual_rig.cpp test_grasped_object.cpp test_gripper_rig.cpp test_hand_rig.cpp test_object_support.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_plant)
