# Tests of the apps' config loading; only where the apps are built (toml++ present).
if(TARGET softgrip_rigapp)
  softgrip_gtest(test_rig_config SOURCES test_rig_config.cpp test_gripper_config.cpp test_gripper_plant_app.cpp test_params_file.cpp test_one_period.cpp test_one_period_hand.cpp test_one_period_gripper.cpp test_settings_toml.cpp DEPS softgrip_rigapp)
  target_compile_definitions(test_rig_config PRIVATE SOFTGRIP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
else()
  message(STATUS "softgrip: rig apps not built: skipping tests/cpp/apps")
endif()
