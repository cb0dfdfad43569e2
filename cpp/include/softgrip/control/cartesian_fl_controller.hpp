// Feedback linearisation in task space (the baseline of the thesis's Fig 5-14): computed
// torque with the controller's nominal model and nominal lengths, nothing adapted.
//   x from the camera carried to now (TipEstimatorT, nominal lengths), e = x - x_d,
//   de = J dq - dx_d, J = d(Y_k(q) L_nominal)/dq
//   dq_r  = J^+ (dx_d - lambda e),  ddq_r = J^+ (ddx_d - lambda de - dJ dq_r)
//   tau   = M ddq_r + C dq_r + D dq_r + G + K q       (= Y_d(q, dq, dq_r, ddq_r) theta_nominal)
//   p     = clip(tau ./ alpha, 0, p_max)
// With the exact model the loop becomes M s' + (C + D) s = 0, s = dq - dq_r, so s -> 0 and
// then de + lambda e = 0: the tip error decays at rate lambda. The acceleration-level form
// (ddq* = J^+ (ddx_d - Kd de - Kp e - dJ dq), tau = M ddq* + ...) does not survive the
// 1 kHz zero-order hold on this finger: segment 2's D/M is ~1/(1.3 ms), so within one
// period the damping absorbs the commanded acceleration and the tip barely follows (8 mm of
// error stayed 7 mm on the exact model); linearising onto the velocity-level surface puts
// the damping on the controller's side (docs/control.md, "Cartesian control").
#pragma once

#include <limits>

#include "softgrip/control/controller.hpp"
#include "softgrip/control/pressure_allocation.hpp"
#include "softgrip/control/tip_estimator.hpp"
#include "softgrip/control/velocity_filter.hpp"
#include "softgrip/model/regressor.hpp"

namespace softgrip {

struct CartesianFlGains {
  double lambda = 8.0;  ///< [1/s]: rate of the tip error's decay
  double singularity_damping = 0.005;  ///< mu [m] of the damped inverse
  double velocity_cutoff_hz = 20.0;
  double p_max = 2.0;
  double rate_limit = std::numeric_limits<double>::infinity();
};

template <int N>
class CartesianFlControllerT final : public TipControllerT<N> {
 public:
  /// @throw std::invalid_argument on a negative or non-finite gain.
  CartesianFlControllerT(const FingerModelT<N>& nominal, const CartesianFlGains& gains = CartesianFlGains());

  void reset(const MeasurementT<N>& m) override;
  const Vec<N>& step(double dt, const MeasurementT<N>& m, const TipReference& r) override;
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return "cartesian_fl"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return model_.n(); }
  unsigned reads() const override { return kSignalAngles | kSignalTip; }
  const Vec2& tipEstimate() const { return tips_.tip(); }

 private:
  FingerModelT<N> model_;
  FingerDataT<N> data_;
  ThetaVec<N> theta_;
  CartesianFlGains g_;
  PressureAllocationT<N> alloc_;
  VelocityFilterT<N> filter_;
  TipEstimatorT<N> tips_;
  Vec<N> dqr_, ddq_, tau_;
  Vec2 e_ = Vec2::Zero(), de_ = Vec2::Zero();
  ControllerFault fault_ = ControllerFault::Ok;
  SignalSet signals_;
};

using CartesianFlController2 = CartesianFlControllerT<2>;
using CartesianFlController = CartesianFlControllerT<Dynamic>;
extern template class CartesianFlControllerT<2>;
extern template class CartesianFlControllerT<Dynamic>;

}  // namespace softgrip
