// A controller that commands fixed chamber pressures: rig bring-up (`softgrip-rig
// --controller constant`) and open-loop runs through the closed-loop machinery.
#pragma once

#include "softgrip/control/controller.hpp"

namespace softgrip {

/// Its one setting (the rig's [controller.constant]).
struct ConstantPressureGains {
  Eigen::VectorXd p = Eigen::VectorXd::Constant(1, 0.5);  ///< [bar], 1 (every chamber) or n entries
};

template <int N>
class ConstantPressureControllerT final : public ControllerT<N> {
 public:
  /// p [bar], one per chamber; the supervisor still clamps and rate-limits it on the rig.
  explicit ConstantPressureControllerT(const Vec<N>& p) : p_(p) {}
  void reset(const MeasurementT<N>&) override {}
  const Vec<N>& step(double, const MeasurementT<N>&, const ReferenceT<N>&) override { return p_; }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "constant"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return static_cast<int>(p_.size()); }

 private:
  Vec<N> p_;
  SignalSet signals_;
};

using ConstantPressureController2 = ConstantPressureControllerT<2>;

}  // namespace softgrip
