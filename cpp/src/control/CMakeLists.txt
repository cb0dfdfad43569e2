softgrip_layer(control
  SOURCES pid_controller.cpp adaptive_sliding_controller.cpp reference.cpp
  DEPS softgrip_model)
if(TARGET softgrip_plant)
  target_link_libraries(softgrip_control PUBLIC softgrip_plant)
endif()
