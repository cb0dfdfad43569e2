// Closed-loop simulation in one call: the controller runs at the rig's sample rate on the
// rig's sensor readings, the rig integrates the plant (RK4 with sub-steps) between samples,
// and every signal is logged into preallocated matrices (row k = sample k at t_k).
//
// Order within a period k (as on the real rig): read measurement m_k, evaluate the reference
// at t_k, step the controller, log, send the command, advance the plant by one period (the
// command is held: zero-order hold).
//
// Rig: any type with reset(q0), setCommand(p), advance(), measurement(), time(), q(), dq(),
// chamberPressure(), tip(), tipForce(), truth() and config().sample_rate [Hz] -- the virtual
// rig (plant layer) and IdealRigT.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/control/adaptive_sliding_controller.hpp"
#include "softgrip/control/reference.hpp"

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
  Eigen::VectorXd lyapunov;                  ///< true V (4-11), K; empty unless requested
  std::string controller;
};

struct ClosedLoopOptions {
  /// Log the true Lyapunov function (4-11) of an adaptive-sliding controller each sample
  /// (uses the rig's truth and tip force; analysis only, costs a dynamics evaluation).
  bool log_lyapunov = false;
};

/// Run `duration` [s] from rest at q0 [rad]: K = round(duration * sample_rate) samples.
/// @throw std::invalid_argument when sizes disagree or duration is not positive.
template <int N, class Rig>
ClosedLoopLog simulateClosedLoop(Rig& rig, ControllerT<N>& controller,
                                 const ReferenceGeneratorT<N>& reference, double duration,
                                 const Vec<N>& q0,
                                 const ClosedLoopOptions& options = ClosedLoopOptions()) {
  const int n = rig.truth().n();
  if (controller.n() != n || reference.n() != n || q0.size() != n)
    throw std::invalid_argument("closed loop: rig, controller, reference and q0 must have the "
                                "same number of segments");
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument("closed loop: duration must be > 0");
  const double rate = rig.config().sample_rate;
  const double dt = 1.0 / rate;
  const Eigen::Index K = std::max<Eigen::Index>(1, Eigen::Index(std::llround(duration * rate)));
  const auto* adaptive = dynamic_cast<const AdaptiveSlidingControllerT<N>*>(&controller);
  const bool log_v = options.log_lyapunov && adaptive != nullptr;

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
  if (log_v) log.lyapunov.resize(K);

  rig.reset(q0);
  controller.reset(rig.measurement());
  ReferenceT<N> r = reference.make();
  for (Eigen::Index k = 0; k < K; ++k) {
    const MeasurementT<N>& m = rig.measurement();
    const double t = rig.time();
    reference.evaluate(t, r);
    if (log_v)
      log.lyapunov[k] = adaptive->lyapunov(rig.truth(), rig.q(), rig.dq(), r, rig.tipForce());
    const Vec<N>& p = controller.step(dt, m, r);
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
    rig.setCommand(p);
    rig.advance();
  }
  return log;
}

}  // namespace softgrip
