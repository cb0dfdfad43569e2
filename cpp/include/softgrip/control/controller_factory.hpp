// A controller by name, for configuration files and the rig's command line
// (`softgrip-rig --controller pid|adaptive_sliding`). Construction allocates; step() does not.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/pid_controller.hpp"

namespace softgrip {

/// Names makeController accepts.
inline const char* controllerNames() { return "pid, adaptive_sliding"; }

/// model: the controller's model (PID uses only its alpha; adaptive-sliding takes its masses,
/// stiffness and damping as the initial estimate). Gains of the other controller are ignored.
/// @throw std::invalid_argument for an unknown name (listing the known ones) or bad gains.
template <int N>
std::unique_ptr<ControllerT<N>> makeController(const std::string& name,
                                               const FingerModelT<N>& model,
                                               const PidGains& pid = PidGains(),
                                               const AdaptiveSlidingGains& adaptive =
                                                   AdaptiveSlidingGains()) {
  if (name == "pid") return std::make_unique<PidControllerT<N>>(model.alpha, pid);
  if (name == "adaptive_sliding")
    return std::make_unique<AdaptiveSlidingControllerT<N>>(model, adaptive);
  throw std::invalid_argument("controller '" + name + "': unknown; expected one of " +
                              std::string(controllerNames()));
}

}  // namespace softgrip
