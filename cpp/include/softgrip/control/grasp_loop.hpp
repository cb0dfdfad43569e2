// Closed-loop simulation of a two-finger gripper holding an object (thesis chapter 7), in one
// call: the gripper controller runs at the rig's sample rate on both fingers' readings, the rig
// integrates the fingers and the object between samples, and every signal is logged into
// preallocated matrices (row k = sample k at t_k). The periods are the single-finger
// simulator's (simulated_periods.hpp), as on the rig: measurement -> reference -> controller ->
// (supervisor) -> command, then one rig period under the held command.
//
// The controller sees only what the rig measures (both fingers' angles and pressures, and the
// camera tips when the rig has them); the object's pose, the contact forces and the slip are
// the simulator's truth, logged for scoring only. The log ends with whether and when the
// object dropped: a controller cannot hide a lost grasp.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/control/simulated_periods.hpp"
#include "softgrip/control/grasp_reference.hpp"
#include "softgrip/control/grasp_sequence.hpp"

namespace softgrip {

/// The common columns (ClosedLoopLog: q, tip, ... K x 4, finger 1 then finger 2, the tips and
/// their forces in the gripper frame; the cameras' tip samples of both fingers when the rig
/// has them) and the object's truth.
struct GraspLog : ClosedLoopLog {
  Eigen::MatrixXd object, object_velocity;    ///< object pose (x, y [m], angle [rad]) and its rate, K x 3
  Eigen::MatrixXd normal_force, tangential_force;  ///< per contact [N], K x 2
  Eigen::MatrixXd slip;                       ///< accumulated slip distance per contact [m], K x 2
  Eigen::MatrixXi in_contact;                 ///< 0/1 per contact, K x 2
  bool object_enabled = true;
  bool dropped = false;                       ///< the rig's drop verdict at the end of the run
  double drop_time = -1.0;                    ///< [s], < 0 when the object was held throughout
};

/// Run `duration` [s] from rest at q0 (4 angles [rad]); the object, when the rig has one, starts
/// at rest between the tips (the rig's reset). With `p0` [bar] the chambers start at those
/// pressures, the valves holding them (a grasp already made: without it the fingers start
/// vented and sag until the valves catch up). K = round(duration * sample_rate) samples.
/// `supervisor` may be null. @throw std::invalid_argument for a non-positive duration, a
/// non-finite q0 or p0, or a rig that lacks a signal the controller reads.
/// The gripper's signal path (ClosedLoopOptionsT<4, GripperReference>: supervisor, sense,
/// actuate, command_delay, take_over; `analysis` is not used): with softgrip-rig's supervisor,
/// calibration and take-over it is the gripper's offline twin.
using GraspLoopOptions = ClosedLoopOptionsT<4, GripperReference>;

template <class Rig>
GraspLog simulateGrasp(Rig& rig, GripperControllerT& controller, const GraspReferenceGenerator& reference,
                       double duration, const Vec<4>& q0, const Vec<4>* p0, const GraspLoopOptions& options);

template <class Rig>
GraspLog simulateGrasp(Rig& rig, GripperControllerT& controller, const GraspReferenceGenerator& reference,
                       double duration, const Vec<4>& q0, const Vec<4>* p0 = nullptr,
                       CommandSupervisorT<4>* supervisor = nullptr) {
  GraspLoopOptions options;
  options.supervisor = supervisor;
  return simulateGrasp(rig, controller, reference, duration, q0, p0, options);
}

template <class Rig>
GraspLog simulateGrasp(Rig& rig, GripperControllerT& controller, const GraspReferenceGenerator& reference,
                       double duration, const Vec<4>& q0, const Vec<4>* p0, const GraspLoopOptions& options) {
  if (!q0.allFinite()) throw std::invalid_argument("grasp loop: q0 must be 4 finite angles [rad]");
  if (p0 && !p0->allFinite()) throw std::invalid_argument("grasp loop: p0 must be 4 finite pressures [bar]");
  const double rate = rig.config().finger[0].sample_rate;
  const Eigen::Index K = detail::periodsOf(duration, rate, options, "grasp loop");
  requireSignals(rig.provides(), controller.reads(), controller.name());

  GraspLog log;
  log.space = record::Space::Gripper;
  log.object_enabled = rig.config().object_enabled;
  if (rig.provides() & kSignalTip) log.measurement_names = detail::tipChannelNames(2);  // the cameras' tips
  detail::sizeLog<GripperReference>(log, K, 4, 4, controller);
  for (auto* m : {&log.object, &log.object_velocity}) m->resize(K, 3);
  for (auto* m : {&log.normal_force, &log.tangential_force, &log.slip}) m->resize(K, 2);
  log.in_contact.resize(K, 2);

  rig.reset(q0);
  if (p0) {
    const auto pose = rig.objectPose();  // the default start: centred between the tips
    rig.reset(q0, pose, *p0);
    rig.setCommand(*p0);
  }
  // A controller that makes its grasp says when the object may leave its support
  // (grasp_sequence.hpp): the support is taken away and put back on its word, as the arm
  // carrying the hand would lift the object off a table and set it down. A scheduled support
  // (the virtual rig's, which hears nothing from the controller) keeps its own schedule.
  const int phase_signal = rig.config().support.scheduled() ? -1 : controller.signals().index("grasp_phase");
  auto after = [&](Eigen::Index k, const MeasurementT<4>& m) {
    if (log.measurement.cols() > 0) detail::logTips(log, k, m, 2);
    log.object.row(k) = rig.objectPose().transpose();
    log.object_velocity.row(k) = rig.objectVelocity().transpose();
    for (int i = 0; i < 2; ++i) {
      const auto c = rig.contact(i);
      log.normal_force(k, i) = c.normal_force;
      log.tangential_force(k, i) = c.tangential_force;
      log.slip(k, i) = c.slip_distance;
      log.in_contact(k, i) = c.in_contact ? 1 : 0;
    }
    if (phase_signal >= 0 && controller.signals()[phase_signal] >= 0.0)
      rig.setSupport(GraspSequence::supportWanted(GraspPhase(int(controller.signals()[phase_signal]))));
  };
  detail::runPeriods<4, GripperReference>(rig, controller, reference, 1.0 / rate, options,
                                          p0 ? *p0 : Vec<4>::Zero(), log, [](Eigen::Index, double) {}, after);
  log.dropped = rig.dropped();
  log.drop_time = rig.dropTime();
  return log;
}

}  // namespace softgrip
