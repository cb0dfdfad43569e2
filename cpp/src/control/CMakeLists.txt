# Control layer: controllers, references, the ideal rig and the closed-loop simulator
# (header-only template over any rig type, so the layer itself needs only the model).
softgrip_layer(control
  SOURCES pid_controller.cpp adaptive_sliding_controller.cpp reference.cpp tip_reference.cpp grasp_reference.cpp
          cartesian_adaptive_controller.cpp cartesian_fl_controller.cpp shaped_locked_controller.cpp grasp_sequence.cpp fingerwise_controller.cpp
  DEPS softgrip_model)
