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
// The same function runs joint-space controllers (ControllerT, a ReferenceGeneratorT) and
// fingertip controllers (TipControllerT, a TipReferenceGenerator). Before the first period it
// checks that the rig provides every signal the controller reads.
//
// The log has fixed columns for the plant's truth and the controller's command, and named
// columns that the parts of the run supply: the reference's (ReferenceTraits::names: qd_i...
// or xd_x, xd_y...), the measurement's tip channels when the rig has a tip source, and the
// controller's internal signals (SignalSet). toRecord() (run_record.hpp) lays it out as the
// record softgrip-rig writes (core/record_schema.hpp).
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "softgrip/control/control_period.hpp"
#include "softgrip/control/reference.hpp"
#include "softgrip/control/rig_concept.hpp"
#include "softgrip/control/tip_reference.hpp"
#include "softgrip/model/finger_model.hpp"

namespace softgrip {

struct ClosedLoopLog {
  record::Space space = record::Space::Joint;  ///< the reference's (joint or tip)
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
  /// [m], tip_valid 0/1, tip_seq), else empty.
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
  ClosedLoopAnalysisT<N, Reference> analysis;  ///< logged in ClosedLoopLog::analysis when set
  // The rig's signal path, so that a simulated run sees what softgrip-rig does:
  CommandSupervisorT<N>* supervisor = nullptr;    ///< clamp and slope limit, every period
  std::function<void(MeasurementT<N>&)> sense;    ///< reading -> what the controller sees (e.g. ADC counts and back)
  std::function<void(Vec<N>&)> actuate;           ///< command -> what the valves apply (e.g. DAC counts)
  int command_delay = 0;                          ///< periods from command to plant: 0 or 1
  /// The run takes over a plant already pressurised: the supervisor starts from the measured
  /// chamber pressures (ControlPeriodT's take-over), as softgrip-rig's gripper run does.
  bool take_over = false;
};
using ClosedLoopOptions = ClosedLoopOptionsT<2>;
template <int N>
using TipClosedLoopOptionsT = ClosedLoopOptionsT<N, TipReference>;

namespace detail {
inline const char* kTipChannels[] = {"tip_t", "tip_x", "tip_y", "tip_valid", "tip_seq"};
}  // namespace detail

/// Run `duration` [s] from rest at q0 [rad]: K = round(duration * sample_rate) samples.
/// `reference` is a ReferenceGeneratorT<N> for a joint-space controller, a
/// TipReferenceGenerator for a fingertip controller.
/// @throw std::invalid_argument when sizes disagree, duration is not positive, or the rig
/// does not provide what the controller reads.
template <int N, class Reference, class Rig, class Generator>
ClosedLoopLog simulateClosedLoop(Rig& rig, ControllerForT<N, Reference>& controller,
                                 const Generator& reference, double duration, const Vec<N>& q0,
                                 const ClosedLoopOptionsT<N, Reference>& options = ClosedLoopOptionsT<N, Reference>()) {
  static_assert(IsClosedLoopRig<Rig, N>::value,
                "simulateClosedLoop: Rig must have reset(q0), setCommand(p), advance(), measurement(), "
                "provides(), time(), q(), dq(), chamberPressure(), tip(), tipForce(), truth() and "
                "config().sample_rate (control/rig_concept.hpp)");
  constexpr bool joint = std::is_same_v<Reference, JointReferenceT<N>>;
  static_assert(!joint || std::is_base_of_v<ReferenceGeneratorT<N>, Generator>,
                "a joint-space controller follows a ReferenceGeneratorT (bending angles)");
  static_assert(joint || std::is_base_of_v<TipReferenceGenerator, Generator>,
                "a fingertip controller follows a TipReferenceGenerator (tip positions)");
  const int n = rig.truth().n();
  bool sizes_agree = controller.n() == n && q0.size() == n;
  if constexpr (joint) sizes_agree = sizes_agree && reference.n() == n;
  if (!sizes_agree)
    throw std::invalid_argument("closed loop: rig, controller, reference and q0 must have the "
                                "same number of segments");
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument("closed loop: duration must be > 0");
  if (options.command_delay != 0 && options.command_delay != 1)
    throw std::invalid_argument("closed loop: command_delay must be 0 or 1");
  const unsigned provides = rig.provides();
  requireSignals(provides, controller.reads(), controller.name());
  const double rate = rig.config().sample_rate;
  const double dt = 1.0 / rate;
  const Eigen::Index K = std::max<Eigen::Index>(1, Eigen::Index(std::llround(duration * rate)));
  const bool analyse = static_cast<bool>(options.analysis);
  const bool log_tip = (provides & kSignalTip) != 0;
  // A hand (plant/hand_rig.hpp) is a plant of many fingers: its truth is no FingerModelT, so
  // the analysis, a function of one finger's state, has nothing to look at.
  constexpr bool one_finger = std::is_convertible_v<decltype(rig.truth()), const FingerModelT<N>&>;
  if (!one_finger && options.analysis)
    throw std::invalid_argument("closed loop: options.analysis needs a single-finger plant");

  ClosedLoopLog log;
  log.controller = controller.name();
  log.fingers = static_cast<int>(rig.tip().size() / 2);
  log.space = joint ? record::Space::Joint : record::Space::Tip;
  log.t.resize(K);
  for (auto* m : {&log.q, &log.dq, &log.q_meas, &log.p_meas, &log.p_cmd, &log.p_chamber}) m->resize(K, n);
  log.tip.resize(K, rig.tip().size());
  log.tip_force.resize(K, rig.tipForce().size());
  log.fault.resize(K);
  log.reference_names = ReferenceTraits<Reference>::names(n);
  log.reference.resize(K, Eigen::Index(log.reference_names.size()));
  if (log_tip) log.measurement_names.assign(std::begin(detail::kTipChannels), std::end(detail::kTipChannels));
  log.measurement.resize(K, Eigen::Index(log.measurement_names.size()));
  log.signal_names = controller.signals().names();
  log.signals.resize(K, controller.signals().size());
  if (analyse) log.analysis.resize(K);

  rig.reset(q0);
  ControlPeriodT<N, Reference> period(
      controller, [&reference](double t, Reference& r) { reference.evaluate(t, r); }, options.supervisor,
      options.take_over);
  MeasurementT<N> m = rig.measurement();  // sized once: the copies below reuse its storage
  Vec<N> applied = Vec<N>::Zero(n), in_flight = Vec<N>::Zero(n);
  Reference r_analysis = ReferenceTraits<Reference>::zero(n);
  auto sense = [&] {
    m = rig.measurement();
    if (options.sense) options.sense(m);
  };
  sense();
  period.start(m);
  for (Eigen::Index k = 0; k < K; ++k) {
    sense();
    const double t = rig.time();
    if constexpr (one_finger) {
      if (analyse) {  // before the step: the state at t_k with the estimates held then
        reference.evaluate(t, r_analysis);
        log.analysis[k] = options.analysis(rig.truth(), rig.q(), rig.dq(), r_analysis, rig.tipForce());
      }
    }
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
    if (log_tip)
      log.measurement.row(k) << m.tips[0].t, m.tips[0].x.x(), m.tips[0].x.y(), m.tips[0].valid ? 1.0 : 0.0, double(m.tips[0].seq);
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
