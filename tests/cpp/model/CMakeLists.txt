softgrip_gtest(test_model
  SOURCES test_pcc_functions.cpp test_kinematics.cpp test_dynamics.cpp test_integrator.cpp
  DEPS softgrip_model)
# Separate executable: it interposes malloc to count allocations.
softgrip_gtest(test_model_no_alloc SOURCES test_no_alloc.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_model)
