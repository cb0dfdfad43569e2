softgrip_gtest(test_plant
  SOURCES test_virtual_rig.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_plant)
