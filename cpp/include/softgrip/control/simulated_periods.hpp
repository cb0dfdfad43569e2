// The simulated control periods, written once for every simulated run (one finger, a hand of
// K fingers, a gripper holding an object): read the plant's measurement (through the rig's
// sense path), one ControlPeriodT, log the period, command the plant (through the actuate
// path, optionally one period late), advance the plant one period under the held command.
// simulateClosedLoop and simulateGrasp differ only in what they check first and in the
// plant's own truth they log beside the common columns (`before`, `after`).
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/control/control_period.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/control/tip_reference.hpp"
#include "softgrip/core/record_schema.hpp"
#include "softgrip/model/finger_model.hpp"

namespace softgrip {

/// A simulated run's matrices, row k = period k at t_k: the columns every plant has.
struct ClosedLoopLog {
  record::Space space = record::Space::Joint;  ///< the reference's (joint, tip or gripper)
  int fingers = 1;                           ///< a hand's F (its q stacks F fingers finger-major)
  Eigen::VectorXd t;                         ///< sample times [s], K
  Eigen::MatrixXd q, dq;                     ///< true bending angles/rates, K x n
  Eigen::MatrixXd q_meas, p_meas;            ///< what the controller saw, K x n
  Eigen::MatrixXd p_cmd, p_chamber;          ///< command sent, true chamber pressure [bar]
  /// True tip [m] and tip force [N], K x 2 (a hand of F fingers: K x 2F, x1, y1, x2, ...)
  Eigen::MatrixXd tip, tip_force;
  Eigen::VectorXi fault;                     ///< ControllerFault as int, K
  std::vector<std::string> reference_names;  ///< the reference type's columns
  Eigen::MatrixXd reference;                 ///< K x reference_names.size()
  /// Tip channels of the measurement when the rig has a tip source (tip_t [s], tip_x, tip_y
  /// [m], tip_valid 0/1, tip_seq; each for every finger: detail::tipChannelNames), else empty.
  std::vector<std::string> measurement_names;
  Eigen::MatrixXd measurement;               ///< K x measurement_names.size()
  std::vector<std::string> signal_names;     ///< controller's internal signals
  Eigen::MatrixXd signals;                   ///< K x signal count
  Eigen::VectorXd analysis;                  ///< options.analysis each sample, K; empty without
  std::string controller;

  /// Column of a named channel (reference, measurement or signal), by name.
  /// @throw std::out_of_range when no channel has that name.
  Eigen::VectorXd channel(const std::string& name) const {
    auto find = [&](const std::vector<std::string>& names) -> int {
      for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
      return -1;
    };
    if (int i = find(reference_names); i >= 0) return reference.col(i);
    if (int i = find(measurement_names); i >= 0) return measurement.col(i);
    if (int i = find(signal_names); i >= 0) return signals.col(i);
    throw std::out_of_range("closed-loop log: no channel named " + name);
  }
  /// Joint-space runs: the reference's q_d, dq_d, ddq_d (derivative 0, 1, 2), K x n.
  Eigen::MatrixXd jointReference(int derivative = 0) const {
    const Eigen::Index n = q.cols();
    if (space != record::Space::Joint)
      throw std::logic_error("closed-loop log: not a joint-space run");
    return reference.middleCols(derivative * n, n);
  }
};

/// A quantity computed each sample from the true state, for analysis only (e.g. the
/// adaptive-sliding controller's Lyapunov function (4-11): lyapunovAnalysis()).
template <int N, class Reference = JointReferenceT<N>>
using ClosedLoopAnalysisT = std::function<double(const FingerModelT<N>& truth, const Vec<N>& q, const Vec<N>& dq,
                                                 const Reference& r, const Vec2& tip_force)>;

template <int N, class Reference = JointReferenceT<N>>
struct ClosedLoopOptionsT {
  ClosedLoopAnalysisT<N, Reference> analysis;  ///< logged in ClosedLoopLog::analysis when set (one finger)
  // The rig's signal path, so that a simulated run sees what softgrip-rig does:
  CommandSupervisorT<N>* supervisor = nullptr;    ///< clamp and slope limit, every period
  std::function<void(MeasurementT<N>&)> sense;    ///< reading -> what the controller sees (e.g. ADC counts and back)
  std::function<void(Vec<N>&)> actuate;           ///< command -> what the valves apply (e.g. DAC counts)
  int command_delay = 0;                          ///< periods from command to plant: 0 or 1
  /// The run takes over a plant already pressurised: the supervisor starts from the measured
  /// chamber pressures (ControlPeriodT's take-over), as softgrip-rig's gripper run does.
  bool take_over = false;
};

namespace detail {

/// K = round(duration * rate) periods, at least one. @throw std::invalid_argument for a
/// duration that is not positive and finite, or a command delay other than 0 or 1.
template <class Options>
Eigen::Index periodsOf(double duration, double rate, const Options& path, const char* who) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument(std::string(who) + ": duration must be > 0");
  if (path.command_delay != 0 && path.command_delay != 1)
    throw std::invalid_argument(std::string(who) + ": command_delay must be 0 or 1");
  return std::max<Eigen::Index>(1, Eigen::Index(std::llround(duration * rate)));
}

/// The measurement's tip channels of `fingers` fingers, in the record's order (its tip_sample
/// group: each channel for every finger, then the next channel).
inline std::vector<std::string> tipChannelNames(int fingers) {
  std::vector<std::string> out;
  for (const char* c : {"tip_t", "tip_x", "tip_y", "tip_valid", "tip_seq"})
    for (int f = 1; f <= fingers; ++f) out.push_back(record::fingerColumn(c, fingers, f));
  return out;
}

/// Period k's camera tips of the first `fingers` fingers into log.measurement (tipChannelNames).
template <int N>
void logTips(ClosedLoopLog& log, Eigen::Index k, const MeasurementT<N>& m, int fingers) {
  for (int f = 0; f < fingers; ++f) {
    const TipSample& s = m.tips[std::size_t(f)];
    log.measurement(k, f) = s.t;
    log.measurement(k, fingers + f) = s.x.x();
    log.measurement(k, 2 * fingers + f) = s.x.y();
    log.measurement(k, 3 * fingers + f) = s.valid ? 1.0 : 0.0;
    log.measurement(k, 4 * fingers + f) = double(s.seq);
  }
}

/// Sizes the common columns of K periods of a plant of n segments and `tips` tip coordinates.
template <class Reference, class Controller>
void sizeLog(ClosedLoopLog& log, Eigen::Index K, int n, Eigen::Index tips, const Controller& controller) {
  log.controller = controller.name();
  log.fingers = static_cast<int>(tips / 2);
  log.t.resize(K);
  for (auto* m : {&log.q, &log.dq, &log.q_meas, &log.p_meas, &log.p_cmd, &log.p_chamber}) m->resize(K, n);
  log.tip.resize(K, tips);
  log.tip_force.resize(K, tips);
  log.fault.resize(K);
  log.reference_names = ReferenceTraits<Reference>::names(n);
  log.reference.resize(K, Eigen::Index(log.reference_names.size()));
  log.measurement.resize(K, Eigen::Index(log.measurement_names.size()));
  log.signal_names = controller.signals().names();
  log.signals.resize(K, controller.signals().size());
}

/// Runs log.t.size() periods of `controller` on `rig` (already reset) and fills the common
/// columns. `in_flight` is the command the plant holds before the first period (what a
/// one-period-late valve applies first). before(k, t): after the reading of period k, before
/// its step; after(k, m): after the period is logged, before its command goes out.
template <int N, class Reference, class Rig, class Generator, class Before, class After>
void runPeriods(Rig& rig, ControllerForT<N, Reference>& controller, const Generator& reference, double dt,
                const ClosedLoopOptionsT<N, Reference>& path, Vec<N> in_flight, ClosedLoopLog& log, Before&& before,
                After&& after) {
  ControlPeriodT<N, Reference> period(
      controller, [&reference](double t, Reference& r) { reference.evaluate(t, r); }, path.supervisor,
      path.take_over);
  MeasurementT<N> m = rig.measurement();  // sized once: the copies below reuse its storage
  Vec<N> applied = in_flight;
  auto sense = [&] {
    m = rig.measurement();
    if (path.sense) path.sense(m);
  };
  sense();
  period.start(m);
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    sense();
    const double t = rig.time();
    before(k, t);
    period.step(true, m, t, dt, dt);
    const Vec<N>& p = period.command();
    log.t[k] = t;
    log.q.row(k) = rig.q().transpose();
    log.dq.row(k) = rig.dq().transpose();
    log.q_meas.row(k) = m.q.transpose();
    log.p_meas.row(k) = m.p.transpose();
    log.p_cmd.row(k) = p.transpose();
    log.p_chamber.row(k) = rig.chamberPressure().transpose();
    ReferenceTraits<Reference>::write(period.reference(), log.reference.row(k));
    log.tip.row(k) = rig.tip().transpose();
    log.tip_force.row(k) = rig.tipForce().transpose();
    log.fault[k] = static_cast<int>(controller.fault());
    log.signals.row(k) = controller.signals().values().transpose();
    after(k, m);
    applied = p;
    if (path.actuate) path.actuate(applied);
    rig.setCommand(path.command_delay > 0 ? in_flight : applied);
    in_flight = applied;
    rig.advance();
  }
}

}  // namespace detail
}  // namespace softgrip
