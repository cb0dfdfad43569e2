// Everything of the control layer in one include.
#pragma once
#include "softgrip/control/adaptive_gain_presets.hpp"
#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/controller.hpp"
#include "softgrip/control/controller_factory.hpp"
#include "softgrip/control/ideal_rig.hpp"
#include "softgrip/control/input_check.hpp"
#include "softgrip/control/pid_controller.hpp"
#include "softgrip/control/pressure_allocation.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/control/velocity_filter.hpp"
