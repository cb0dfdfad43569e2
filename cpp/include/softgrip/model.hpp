// Everything of the model layer in one include.
#pragma once
#include "softgrip/model/dynamics.hpp"
#include "softgrip/model/finger_data.hpp"
#include "softgrip/model/finger_model.hpp"
#include "softgrip/model/kinematics.hpp"
#include "softgrip/model/pcc_functions.hpp"
#include "softgrip/model/regressor.hpp"
#include "softgrip/model/rk4.hpp"
#include "softgrip/model/ros2.hpp"
#include "softgrip/model/simulate.hpp"
#include "softgrip/model/simulate_sampled.hpp"
#include "softgrip/model/stacked_regressor.hpp"
#include "softgrip/model/stability.hpp"
