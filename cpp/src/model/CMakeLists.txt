softgrip_layer(model SOURCES pcc_functions.cpp finger_model.cpp)
