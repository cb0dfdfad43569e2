// The C++ object behind softgrip.Finger: a validated model of any n, plus the fixed-size
// copy for n = 2 that the fast paths (simulation, controllers) run on. Other layers' bindings
// take a FingerHandle wherever Python passes a Finger.
#pragma once

#include <optional>

#include "softgrip/model.hpp"

namespace softgrip::py_bind {

struct FingerHandle {
  FingerModel model;
  std::optional<FingerModel2> model2;  ///< set when n == 2
  mutable FingerData data;             ///< workspace of the Python-facing methods

  explicit FingerHandle(FingerModel m) : model(std::move(m)), data(model) {
    if (model.n() == 2) model2 = model.cast<2>();
  }
  int n() const { return model.n(); }
};

}  // namespace softgrip::py_bind
