softgrip_gtest(test_control
  SOURCES test_pressure_allocation.cpp test_velocity_filter.cpp test_reference.cpp
          test_pid_controller.cpp test_adaptive_sliding_controller.cpp test_adaptive_gain_presets.cpp
          test_closed_loop.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_control softgrip_model)
