// Closed-loop simulation in one call: the controller runs at the rig's sample rate on the
// rig's sensor readings, the rig integrates the plant between samples, and every signal is
// logged into preallocated matrices (row k = sample k at t_k).
//
// Each period is ControlPeriodT's (control_period.hpp), as on the rig: read measurement m_k
// (through the optional `sense` path), reference at t_k, controller step, supervisor (if
// given), log, command to the plant (through the optional `actuate` path, optionally one
// period late), advance the plant by one period (zero-order hold). With softgrip-rig's
// supervisor and calibration as the signal path this *is* its --offline twin.
//
// Rig: any type with reset(q0), setCommand(p), advance(), measurement(), time(), q(), dq(),
// chamberPressure(), tip(), tipForce(), truth() and config().sample_rate [Hz] -- the virtual
// rig (plant layer) and IdealRigT.
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/control/control_period.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/model/finger_model.hpp"

namespace softgrip {

struct ClosedLoopLog {
  Eigen::VectorXd t;                         ///< sample times [s], K
  Eigen::MatrixXd q, dq;                     ///< true bending angles/rates, K x n
  Eigen::MatrixXd q_meas, p_meas;            ///< what the controller saw, K x n
  Eigen::MatrixXd p_cmd, p_chamber;          ///< command sent, true chamber pressure [bar]
  Eigen::MatrixXd q_ref, dq_ref, ddq_ref;    ///< reference, K x n
  Eigen::MatrixXd tip, tip_force;            ///< true tip [m] and tip force [N], K x 2
  Eigen::VectorXi fault;                     ///< ControllerFault as int, K
  std::vector<std::string> signal_names;     ///< controller's internal signals
  Eigen::MatrixXd signals;                   ///< K x signal count
  Eigen::VectorXd analysis;                  ///< options.analysis each sample, K; empty without
  std::string controller;
};

/// A quantity computed each sample from the true state, for analysis only (e.g. the
/// adaptive-sliding controller's Lyapunov function (4-11): lyapunovAnalysis()).
template <int N>
using ClosedLoopAnalysisT = std::function<double(const FingerModelT<N>& truth, const Vec<N>& q, const Vec<N>& dq,
                                                 const ReferenceT<N>& r, const Vec2& tip_force)>;

template <int N>
struct ClosedLoopOptionsT {
  ClosedLoopAnalysisT<N> analysis;  ///< logged in ClosedLoopLog::analysis when set
  // The rig's signal path, so that a simulated run sees what softgrip-rig does:
  CommandSupervisorT<N>* supervisor = nullptr;    ///< clamp and slope limit, every period
  std::function<void(MeasurementT<N>&)> sense;    ///< reading -> what the controller sees (e.g. ADC counts and back)
  std::function<void(Vec<N>&)> actuate;           ///< command -> what the valves apply (e.g. DAC counts)
  int command_delay = 0;                          ///< periods from command to plant: 0 or 1
};
using ClosedLoopOptions = ClosedLoopOptionsT<2>;

/// Run `duration` [s] from rest at q0 [rad]: K = round(duration * sample_rate) samples.
/// @throw std::invalid_argument when sizes disagree or duration is not positive.
template <int N, class Rig>
ClosedLoopLog simulateClosedLoop(Rig& rig, ControllerT<N>& controller,
                                 const ReferenceGeneratorT<N>& reference, double duration,
                                 const Vec<N>& q0,
                                 const ClosedLoopOptionsT<N>& options = ClosedLoopOptionsT<N>()) {
  const int n = rig.truth().n();
  if (controller.n() != n || reference.n() != n || q0.size() != n)
    throw std::invalid_argument("closed loop: rig, controller, reference and q0 must have the "
                                "same number of segments");
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument("closed loop: duration must be > 0");
  if (options.command_delay != 0 && options.command_delay != 1)
    throw std::invalid_argument("closed loop: command_delay must be 0 or 1");
  const double rate = rig.config().sample_rate;
  const double dt = 1.0 / rate;
  const Eigen::Index K = std::max<Eigen::Index>(1, Eigen::Index(std::llround(duration * rate)));
  const bool analyse = static_cast<bool>(options.analysis);

  ClosedLoopLog log;
  log.controller = controller.name();
  log.t.resize(K);
  for (auto* m : {&log.q, &log.dq, &log.q_meas, &log.p_meas, &log.p_cmd, &log.p_chamber,
                  &log.q_ref, &log.dq_ref, &log.ddq_ref})
    m->resize(K, n);
  log.tip.resize(K, 2);
  log.tip_force.resize(K, 2);
  log.fault.resize(K);
  log.signal_names = controller.signals().names();
  log.signals.resize(K, controller.signals().size());
  if (analyse) log.analysis.resize(K);

  rig.reset(q0);
  ControlPeriodT<N> period(controller, [&reference](double t, ReferenceT<N>& r) { reference.evaluate(t, r); },
                           options.supervisor);
  MeasurementT<N> m = rig.measurement();  // sized once: the copies below reuse its storage
  Vec<N> applied = Vec<N>::Zero(n), in_flight = Vec<N>::Zero(n);
  ReferenceT<N> r_analysis = reference.make();
  auto sense = [&] {
    m = rig.measurement();
    if (options.sense) options.sense(m);
  };
  sense();
  period.start(m);
  for (Eigen::Index k = 0; k < K; ++k) {
    sense();
    const double t = rig.time();
    if (analyse) {  // before the step: the state at t_k with the estimates held then
      reference.evaluate(t, r_analysis);
      log.analysis[k] = options.analysis(rig.truth(), rig.q(), rig.dq(), r_analysis, rig.tipForce());
    }
    period.step(true, m, t, dt, dt);
    const ReferenceT<N>& r = period.reference();
    const Vec<N>& p = period.command();
    log.t[k] = t;
    log.q.row(k) = rig.q().transpose();
    log.dq.row(k) = rig.dq().transpose();
    log.q_meas.row(k) = m.q.transpose();
    log.p_meas.row(k) = m.p.transpose();
    log.p_cmd.row(k) = p.transpose();
    log.p_chamber.row(k) = rig.chamberPressure().transpose();
    log.q_ref.row(k) = r.q.transpose();
    log.dq_ref.row(k) = r.dq.transpose();
    log.ddq_ref.row(k) = r.ddq.transpose();
    log.tip.row(k) = rig.tip().transpose();
    log.tip_force.row(k) = rig.tipForce().transpose();
    log.fault[k] = static_cast<int>(controller.fault());
    log.signals.row(k) = controller.signals().values().transpose();
    applied = p;
    if (options.actuate) options.actuate(applied);
    rig.setCommand(options.command_delay > 0 ? in_flight : applied);
    in_flight = applied;
    rig.advance();
  }
  return log;
}

}  // namespace softgrip
