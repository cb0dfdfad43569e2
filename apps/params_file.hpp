// `softgrip-rig --params identified.json`: the controller's model from an identification
// result (the parameter file `softgrip identify --out` writes; docs/rig.md). The rig workflow
// is then: log a protocol, identify, control.
#pragma once

#include <string>

#include "rig_config.hpp"
#include "softgrip/model/finger_model.hpp"

namespace softgrip::apps {

struct IdentifiedParams {
  std::string source;      ///< the file it came from
  FingerModelT<2> model;   ///< lengths, masses, K, D, alpha, gravity of the file
  /// Standard errors in the order of the adaptive controller's theta (masses, K, D); NaN
  /// where the file has none (the masses are measured, not identified).
  Eigen::VectorXd theta_std = Eigen::VectorXd::Constant(6, NAN);
};

/// Reads the JSON parameter file. Required keys: lengths, masses, stiffness, damping, alpha
/// (2 numbers each); optional: gravity (2), std_errors {stiffness, damping, alpha}, and the
/// summary keys identification, units, validation (not read). Unknown keys are refused.
/// @throw ConfigError "file[:line:col]: key: what is wrong".
IdentifiedParams loadIdentifiedParams(const std::string& path);

}  // namespace softgrip::apps
