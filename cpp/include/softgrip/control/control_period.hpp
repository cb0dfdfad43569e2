// One control period, written once: measurement -> reference -> controller -> supervisor ->
// command. The closed-loop simulator, softgrip-rig's RigLoop and its --offline twin all run
// their periods through ControlPeriodT, so a simulated run and a rig run differ only in where
// the measurement comes from and where the command goes (tests/cpp/apps/test_one_period.cpp
// checks the simulator and the rig loop give the same commands to the last bit).
#pragma once

#include <functional>

#include "softgrip/control/controller.hpp"

namespace softgrip {

/// What stands between a controller's output and the valves (softgrip-rig's safety
/// supervisor: clamp to [0, p_max], slope limit). The loop calls it every period with the
/// time since the last command went out; it must not allocate.
template <int N>
class CommandSupervisorT {
 public:
  virtual ~CommandSupervisorT() = default;
  /// The controller's newest output [bar], dt [s] since the last command -> the command sent.
  virtual const Vec<N>& command(const Vec<N>& u, double dt) = 0;
  /// The run takes over chambers already at p [bar] (a grasp in hand): the commands start
  /// from there, not from 0 bar. Default: nothing to do.
  virtual void takeOver(const Vec<N>& /*p*/) {}
};

/// The reference trajectory as the loop sees it: fills r for time t [s]. Must not allocate.
template <int N, class Reference = JointReferenceT<N>>
using ReferenceFnT = std::function<void(double t, Reference& r)>;

/// One period of a controller of either reference space (JointReferenceT or TipReference).
template <int N, class Reference = JointReferenceT<N>>
class ControlPeriodT {
 public:
  using Controller = ControllerForT<N, Reference>;
  /// `supervisor` may be null (the command is then the controller's output); it and the
  /// controller must outlive the period object. `take_over`: the run takes over a plant
  /// already pressurised (a grasp in hand): start() hands the supervisor the measured chamber
  /// pressures, so that the commands move from them at the slope limit instead of venting.
  ControlPeriodT(Controller& controller, ReferenceFnT<N, Reference> reference, CommandSupervisorT<N>* supervisor,
                 bool take_over = false)
      : controller_(controller), reference_(std::move(reference)), supervisor_(supervisor), take_over_(take_over) {
    const int n = controller.n();
    r_ = ReferenceTraits<Reference>::zero(n);
    u_ctrl_ = Vec<N>::Zero(n);
    u_ = Vec<N>::Zero(n);
  }

  /// The run starts from its first measurement; the chambers are vented (command 0), or taken
  /// over at their measured pressures.
  void start(const MeasurementT<N>& m) {
    controller_.reset(m);
    u_ctrl_.setZero();
    u_.setZero();
    if (take_over_ && supervisor_ != nullptr) supervisor_->takeOver(m.p);
  }

  /// One period. With a new measurement (`fresh`), the reference at time t [s] and one
  /// controller step of dt_controller [s]; false if the controller then reports a fault (its
  /// output is zero; the caller decides whether to vent). Fresh or not, the command moves to
  /// the controller's newest output through the supervisor over dt_command [s].
  bool step(bool fresh, const MeasurementT<N>& m, double t, double dt_controller, double dt_command) {
    bool ok = true;
    if (fresh) {
      reference_(t, r_);
      u_ctrl_ = controller_.step(dt_controller, m, r_);
      ok = controller_.fault() == ControllerFault::Ok;
    }
    u_ = supervisor_ != nullptr ? supervisor_->command(u_ctrl_, dt_command) : u_ctrl_;
    return ok;
  }

  const Vec<N>& command() const { return u_; }               ///< to the valves [bar]
  const Vec<N>& controllerOutput() const { return u_ctrl_; }  ///< before the supervisor [bar]
  const Reference& reference() const { return r_; }         ///< of the last fresh period
  const Controller& controller() const { return controller_; }

 private:
  Controller& controller_;
  ReferenceFnT<N, Reference> reference_;
  CommandSupervisorT<N>* supervisor_;
  bool take_over_;
  Reference r_;
  Vec<N> u_ctrl_, u_;
};

}  // namespace softgrip
