softgrip_gtest(test_control
  SOURCES test_pressure_allocation.cpp test_velocity_filter.cpp test_reference.cpp
          test_pid_controller.cpp test_adaptive_sliding_controller.cpp test_adaptive_gain_presets.cpp
          test_closed_loop.cpp test_cartesian.cpp test_tip_load_observer.cpp test_grasp_reference.cpp test_valve_lag_estimator.cpp
          test_composite_adaptation.cpp test_fingerwise.cpp test_grasp_sequence.cpp test_slip_detector.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_control softgrip_plant softgrip_model)

# Typed control spaces: a TipReference handed to a joint controller must not compile.
add_test(NAME TypedReferences.TipReferenceDoesNotCompileIntoAJointController
  COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
          "-DFLAGS=-std=c++17 -I${PROJECT_SOURCE_DIR}/cpp/include -I$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>, -I>"
          -DSNIPPET=${CMAKE_CURRENT_SOURCE_DIR}/typed_reference_snippet.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/typed_reference_check.cmake)

# The two-finger gripper controller (chapter 7): its own executable, so that it builds alone.
softgrip_gtest(test_shaped_locked
  SOURCES test_shaped_locked.cpp ${SOFTGRIP_TEST_HEAP_ALLOCATIONS}
  DEPS softgrip_control softgrip_plant softgrip_model)
