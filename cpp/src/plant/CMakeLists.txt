# Plant layer: the virtual rig (simulated hardware) and the fast simulators used by
# identification.
softgrip_layer(plant SOURCES virtual_rig.cpp grasped_object.cpp gripper_rig.cpp hand_rig.cpp DEPS softgrip_model)
