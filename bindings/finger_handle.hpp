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
  bool isTwo() const { return model2.has_value(); }
  /// The model at size N (the caller has dispatched on isTwo(), e.g. by bySize).
  template <int N>
  const FingerModelT<N>& at() const {
    if constexpr (N == 2) return *model2;
    else return model;
  }
};

}  // namespace softgrip::py_bind
