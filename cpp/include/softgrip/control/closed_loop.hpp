// Closed-loop simulation in one call: the controller runs at the rig's sample rate on the
// rig's sensor readings, the rig integrates the plant between samples, and every signal is
// logged into preallocated matrices (row k = sample k at t_k).
//
// The periods are simulated_periods.hpp's, shared with the grasp simulator: each is
// ControlPeriodT's (control_period.hpp), as on the rig: read measurement m_k (through the
// optional `sense` path), reference at t_k, controller step, supervisor (if given), log,
// command to the plant (through the optional `actuate` path, optionally one period late),
// advance the plant by one period (zero-order hold). With softgrip-rig's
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

#include "softgrip/control/reference.hpp"
#include "softgrip/control/rig_concept.hpp"
#include "softgrip/control/simulated_periods.hpp"
#include "softgrip/control/tip_reference.hpp"
#include "softgrip/model/finger_model.hpp"

namespace softgrip {

using ClosedLoopOptions = ClosedLoopOptionsT<2>;
template <int N>
using TipClosedLoopOptionsT = ClosedLoopOptionsT<N, TipReference>;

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
  const unsigned provides = rig.provides();
  requireSignals(provides, controller.reads(), controller.name());
  const double rate = rig.config().sample_rate;
  const Eigen::Index K = detail::periodsOf(duration, rate, options, "closed loop");
  const bool analyse = static_cast<bool>(options.analysis);
  // A hand (plant/hand_rig.hpp) is a plant of many fingers: its truth is no FingerModelT, so
  // the analysis, a function of one finger's state, has nothing to look at.
  constexpr bool one_finger = std::is_convertible_v<decltype(rig.truth()), const FingerModelT<N>&>;
  if (!one_finger && analyse)
    throw std::invalid_argument("closed loop: options.analysis needs a single-finger plant");

  ClosedLoopLog log;
  log.space = joint ? record::Space::Joint : record::Space::Tip;
  if (provides & kSignalTip) log.measurement_names = detail::tipChannelNames(int(rig.tip().size() / 2));  // every finger's camera
  detail::sizeLog<Reference>(log, K, n, rig.tip().size(), controller);
  if (analyse) log.analysis.resize(K);

  rig.reset(q0);
  Reference r_analysis = ReferenceTraits<Reference>::zero(n);
  auto before = [&]([[maybe_unused]] Eigen::Index k, [[maybe_unused]] double t) {
    if constexpr (one_finger) {
      if (analyse) {  // before the step: the state at t_k with the estimates held then
        reference.evaluate(t, r_analysis);
        log.analysis[k] = options.analysis(rig.truth(), rig.q(), rig.dq(), r_analysis, rig.tipForce());
      }
    }
  };
  auto after = [&](Eigen::Index k, const MeasurementT<N>& m) {
    if (log.measurement.cols() > 0) detail::logTips(log, k, m, log.fingers);
  };
  detail::runPeriods<N, Reference>(rig, controller, reference, 1.0 / rate, options, Vec<N>::Zero(n), log, before,
                                   after);
  return log;
}

}  // namespace softgrip
