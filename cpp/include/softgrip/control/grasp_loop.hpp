// Closed-loop simulation of a two-finger gripper holding an object (thesis chapter 7), in one
// call: the gripper controller runs at the rig's sample rate on both fingers' readings, the rig
// integrates the fingers and the object between samples, and every signal is logged into
// preallocated matrices (row k = sample k at t_k). Each period is ControlPeriodT's, as in the
// single-finger simulator and on the rig: measurement -> reference -> controller -> (supervisor)
// -> command, then one rig period under the held command.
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

#include "softgrip/control/closed_loop.hpp"  // ClosedLoopOptionsT: the signal path
#include "softgrip/control/control_period.hpp"
#include "softgrip/control/grasp_reference.hpp"
#include "softgrip/control/grasp_sequence.hpp"

namespace softgrip {

struct GraspLog {
  Eigen::VectorXd t;                          ///< sample times [s], K
  Eigen::MatrixXd q, dq;                      ///< true angles/rates, K x 4 (finger 1 seg 1, 2, finger 2 seg 1, 2)
  Eigen::MatrixXd q_meas, p_meas;             ///< what the controller saw, K x 4
  Eigen::MatrixXd p_cmd, p_chamber;           ///< command sent, true chamber pressure [bar], K x 4
  Eigen::MatrixXd tip;                        ///< true tips, gripper frame [m], K x 4 (x1, y1, x2, y2)
  Eigen::MatrixXd object, object_velocity;    ///< object pose (x, y [m], angle [rad]) and its rate, K x 3
  Eigen::MatrixXd normal_force, tangential_force;  ///< per contact [N], K x 2
  Eigen::MatrixXd slip;                       ///< accumulated slip distance per contact [m], K x 2
  Eigen::MatrixXi in_contact;                 ///< 0/1 per contact, K x 2
  Eigen::VectorXi fault;                      ///< ControllerFault as int, K
  std::vector<std::string> reference_names;   ///< GripperReference's columns
  Eigen::MatrixXd reference;                  ///< K x 12
  std::vector<std::string> signal_names;      ///< the controller's internal signals
  Eigen::MatrixXd signals;                    ///< K x signal count
  bool object_enabled = true;
  bool dropped = false;                       ///< the rig's drop verdict at the end of the run
  double drop_time = -1.0;                    ///< [s], < 0 when the object was held throughout
  std::string controller;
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
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument("grasp loop: duration must be > 0");
  if (!q0.allFinite()) throw std::invalid_argument("grasp loop: q0 must be 4 finite angles [rad]");
  if (p0 && !p0->allFinite()) throw std::invalid_argument("grasp loop: p0 must be 4 finite pressures [bar]");
  if (options.command_delay != 0 && options.command_delay != 1)
    throw std::invalid_argument("grasp loop: command_delay must be 0 or 1");
  requireSignals(rig.provides(), controller.reads(), controller.name());
  const double rate = rig.config().finger[0].sample_rate;
  const double dt = 1.0 / rate;
  const Eigen::Index K = std::max<Eigen::Index>(1, Eigen::Index(std::llround(duration * rate)));

  GraspLog log;
  log.controller = controller.name();
  log.object_enabled = rig.config().object_enabled;
  log.t.resize(K);
  for (auto* m : {&log.q, &log.dq, &log.q_meas, &log.p_meas, &log.p_cmd, &log.p_chamber, &log.tip})
    m->resize(K, 4);
  for (auto* m : {&log.object, &log.object_velocity}) m->resize(K, 3);
  for (auto* m : {&log.normal_force, &log.tangential_force, &log.slip}) m->resize(K, 2);
  log.in_contact.resize(K, 2);
  log.fault.resize(K);
  log.reference_names = ReferenceTraits<GripperReference>::names(4);
  log.reference.resize(K, Eigen::Index(log.reference_names.size()));
  log.signal_names = controller.signals().names();
  log.signals.resize(K, controller.signals().size());

  rig.reset(q0);
  if (p0) {
    const auto pose = rig.objectPose();  // the default start: centred between the tips
    rig.reset(q0, pose, *p0);
    rig.setCommand(*p0);
  }
  ControlPeriodT<4, GripperReference> period(
      controller, [&reference](double t, GripperReference& r) { reference.evaluate(t, r); }, options.supervisor,
      options.take_over);
  // A controller that makes its grasp says when the object may leave its support
  // (grasp_sequence.hpp): the support is taken away and put back on its word, as the arm
  // carrying the hand would lift the object off a table and set it down. A scheduled support
  // (the virtual rig's, which hears nothing from the controller) keeps its own schedule.
  const int phase_signal = rig.config().support.scheduled() ? -1 : controller.signals().index("grasp_phase");
  MeasurementT<4> m = rig.measurement();
  auto sense = [&] {
    m = rig.measurement();
    if (options.sense) options.sense(m);
  };
  sense();
  period.start(m);
  Vec<4> applied = p0 ? *p0 : Vec<4>::Zero(), in_flight = applied;
  for (Eigen::Index k = 0; k < K; ++k) {
    sense();
    const double t = rig.time();
    period.step(true, m, t, dt, dt);
    const Vec<4>& p = period.command();
    log.t[k] = t;
    log.q.row(k) = rig.q().transpose();
    log.dq.row(k) = rig.dq().transpose();
    log.q_meas.row(k) = m.q.transpose();
    log.p_meas.row(k) = m.p.transpose();
    log.p_cmd.row(k) = p.transpose();
    log.p_chamber.row(k) = rig.chamberPressure().transpose();
    log.tip.row(k) << rig.tip(0).transpose(), rig.tip(1).transpose();
    log.object.row(k) = rig.objectPose().transpose();
    log.object_velocity.row(k) = rig.objectVelocity().transpose();
    for (int i = 0; i < 2; ++i) {
      const auto c = rig.contact(i);
      log.normal_force(k, i) = c.normal_force;
      log.tangential_force(k, i) = c.tangential_force;
      log.slip(k, i) = c.slip_distance;
      log.in_contact(k, i) = c.in_contact ? 1 : 0;
    }
    ReferenceTraits<GripperReference>::write(period.reference(), log.reference.row(k));
    log.fault[k] = static_cast<int>(controller.fault());
    log.signals.row(k) = controller.signals().values().transpose();
    if (phase_signal >= 0 && controller.signals()[phase_signal] >= 0.0)
      rig.setSupport(GraspSequence::supportWanted(GraspPhase(int(controller.signals()[phase_signal]))));
    applied = p;
    if (options.actuate) options.actuate(applied);
    rig.setCommand(options.command_delay > 0 ? in_flight : applied);
    in_flight = applied;
    rig.advance();
  }
  log.dropped = rig.dropped();
  log.drop_time = rig.dropTime();
  return log;
}

}  // namespace softgrip
