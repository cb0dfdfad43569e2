softgrip_gtest(test_model
  SOURCES test_pcc_functions.cpp test_kinematics.cpp test_dynamics.cpp test_integrator.cpp
  DEPS softgrip_model)
