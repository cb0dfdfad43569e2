// FingerwiseControllerT: a hand's bending angles controlled finger by finger. K controllers
// of one finger each (PID, adaptive-sliding, any ControllerT<N>) become one controller of the
// hand's K n stacked segments (model/hand_model.hpp's finger-major order): finger i's
// controller sees only its finger's slice of the measurement and the reference and writes
// only its slice of the command. It serves any K, so the single-finger simulator and loop run
// a hand with it.
//
// A fault on any finger zeroes the whole hand's command (one vent for the hand, as the rig's
// supervisor does) and is reported as the hand's fault; each finger's state stays untouched.
// Signals are the fingers' own, prefixed "f<i>_". step() does not allocate.
#pragma once

#include <memory>
#include <vector>

#include "softgrip/control/controller.hpp"

namespace softgrip {

template <int N>
class FingerwiseControllerT final : public ControllerT<Dynamic> {
 public:
  /// @throw std::invalid_argument for no fingers, a null controller, or fingers whose
  ///        controllers differ in segment count.
  explicit FingerwiseControllerT(std::vector<std::unique_ptr<ControllerT<N>>> controllers);

  void reset(const MeasurementT<Dynamic>& m) override;
  const Vec<Dynamic>& step(double dt, const MeasurementT<Dynamic>& m, const ReferenceT<Dynamic>& r) override;
  ControllerFault fault() const override { return fault_; }
  std::string name() const override { return name_; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return fingers() * segments_; }
  unsigned reads() const override { return reads_; }

  int fingers() const override { return int(fingers_.size()); }
  const ControllerT<N>& finger(int i) const { return *fingers_.at(std::size_t(i)); }

 private:
  void slice(int i, const MeasurementT<Dynamic>& m);

  std::vector<std::unique_ptr<ControllerT<N>>> fingers_;
  int segments_ = 0;
  unsigned reads_ = 0;
  std::string name_;
  std::vector<MeasurementT<N>> meas_;  ///< each finger's slice (sized once)
  std::vector<ReferenceT<N>> ref_;
  Vec<Dynamic> u_;
  SignalSet signals_;
  ControllerFault fault_ = ControllerFault::Ok;
};

extern template class FingerwiseControllerT<2>;
extern template class FingerwiseControllerT<Dynamic>;

}  // namespace softgrip
