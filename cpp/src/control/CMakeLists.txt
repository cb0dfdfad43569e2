# Control layer: controllers, references, the ideal rig and the closed-loop simulator
# (header-only template over any rig type, so the layer itself needs only the model).
softgrip_layer(control
  SOURCES pid_controller.cpp adaptive_sliding_controller.cpp reference.cpp
  DEPS softgrip_model)
