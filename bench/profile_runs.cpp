// Profiling driver (not a test, not a benchmark of its own): one kind of simulated run per
// invocation, for an instruction-count profiler to take apart (bench/profile_runs.py runs it
// under callgrind). Every run is a top-level function of its own, kept out of line, so that the
// profile's inclusive cost of that function is the whole run, setup excluded; inside it the
// library's own out-of-line functions (the rig's advance and sample, the controller's step,
// the reference's evaluate) tell plant, sensing and control apart.
//
// Run:  build/bench/profile_runs <case> [seconds] [--repeat R]
//   cases: finger-adaptive  thesis finger, adaptive sliding (normalised preset), virtual rig
//          finger-pid       the same finger and rig, PID on the thesis PID reference
//          grasp            two fingers holding the chapter-7 object (GripperRig with cameras),
//                           shaped-locked, virtual_rig preset
//          cartesian        Cartesian adaptive (load observer), virtual rig with its camera
//          plant            the virtual rig alone, open loop, under the commands the
//                           finger-adaptive run sent
//          ident            identification's simulator (simulateSampled, one ROS2 step per
//                           sample) under the same commands
//          segments N [calls]  an N-segment finger (dynamic size): `calls` forward dynamics,
//                           ROS2 steps and virtual-rig periods, each in its own function
// With --repeat R the run is repeated R times and the median wall time is printed (a rough
// guide only: the profile counts instructions, not time).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "softgrip/control.hpp"
#include "softgrip/control/grasp_loop.hpp"
#include "softgrip/control/grasp_reference.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"
#include "softgrip/model.hpp"
#include "softgrip/model/simulate_sampled.hpp"
#include "softgrip/plant/gripper_rig.hpp"
#include "softgrip/plant/virtual_rig.hpp"

// The profile tells runs apart by these functions' names: they must stay calls.
#define PROFILE_NOINLINE [[gnu::noinline]]

using namespace softgrip;

namespace profile {

constexpr double kEstimateScale = 0.7;  // chapter 5's controller estimate (masses, K, D scaled)

FingerModel2 estimateOf(const FingerModel2& truth) {
  FingerModel2 e = truth;
  e.mass *= kEstimateScale;
  e.stiffness *= kEstimateScale;
  e.damping *= kEstimateScale;
  return e;
}

// RMSE over the run's second half (after the start's transient), in the units of a and b.
double lateRmse(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const Eigen::Index half = a.rows() / 2;
  return std::sqrt((a.bottomRows(half) - b.bottomRows(half)).squaredNorm() / double(half * a.cols()));
}

// --- the runs: each a whole simulated run, setup done by the caller -------------------------

PROFILE_NOINLINE ClosedLoopLog runFingerAdaptive(VirtualRig2& rig, ControllerT<2>& c, const ReferenceGenerator2& ref,
                                                 double seconds) {
  return simulateClosedLoop<2>(rig, c, ref, seconds, Vec2(0.0, 0.0));
}

PROFILE_NOINLINE ClosedLoopLog runFingerPid(VirtualRig2& rig, ControllerT<2>& c, const ReferenceGenerator2& ref,
                                            double seconds) {
  return simulateClosedLoop<2>(rig, c, ref, seconds, Vec2(0.0, 0.0));
}

PROFILE_NOINLINE GraspLog runGrasp(GripperRig& rig, GripperControllerT& c, const GraspReferenceGenerator& ref,
                                   double seconds, const Vec<4>& q0, const Vec<4>& p0) {
  return simulateGrasp(rig, c, ref, seconds, q0, &p0);
}

PROFILE_NOINLINE ClosedLoopLog runCartesian(VirtualRig2& rig, TipControllerT<2>& c, const TipReferenceGenerator& ref,
                                            double seconds) {
  return simulateClosedLoop<2, TipReference>(rig, c, ref, seconds, Vec2(0.9, 1.1));
}

// The plant alone: reset, then per period the held command and one advance (what
// simulateClosedLoop does to the rig, without a controller or a log).
PROFILE_NOINLINE double runPlantAlone(VirtualRig2& rig, const Eigen::MatrixXd& P) {
  rig.reset(Vec2::Zero());
  double sink = 0.0;
  for (Eigen::Index k = 0; k < P.rows(); ++k) {
    rig.setCommand(P.row(k).transpose());
    rig.advance();
    sink += rig.measurement().q[0];
  }
  return sink;
}

PROFILE_NOINLINE Eigen::MatrixXd runIdentSimulation(const FingerModel2& model, const Eigen::MatrixXd& P) {
  return simulateSampled<2>(model, Vec2(0.0, 0.0), Vec2::Zero(), P, 1e-3, 1);
}

// --- the N-segment finger (item 3's cost against segments) -----------------------------------

FingerModel uniformFinger(int n) {
  // The thesis finger's total length and mass split evenly; each segment the thesis's mean
  // stiffness, damping and pressure gain (the cost per step does not depend on the values).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  return FingerModel(ones * (0.144 / n), ones * (0.0451 / n), ones * 0.069, ones * 0.0029, ones * 0.069);
}

PROFILE_NOINLINE double segmentsForwardDynamics(const FingerModel& f, FingerData& data, int calls) {
  const int n = f.n();
  Eigen::VectorXd q = Eigen::VectorXd::Constant(n, 0.6 / n), dq = Eigen::VectorXd::Constant(n, 0.1),
                  p = Eigen::VectorXd::Constant(n, 0.8);
  double sink = 0.0;
  for (int i = 0; i < calls; ++i) {
    q[0] += 1e-9;
    sink += forwardDynamics(f, data, q, dq, p)[0];
  }
  return sink;
}

PROFILE_NOINLINE double segmentsRos2Steps(const FingerModel& f, FingerData& data, int calls) {
  const int n = f.n();
  Ros2T<Dynamic> ros2(n);
  FingerStateT<Dynamic> x{Eigen::VectorXd::Constant(n, 0.6 / n), Eigen::VectorXd::Zero(n)};
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(n, 0.8);
  for (int i = 0; i < calls; ++i) ros2.step(f, data, x, p, Vec2::Zero(), 1e-3);
  return x.q[0];
}

PROFILE_NOINLINE double segmentsRigPeriods(VirtualRig& rig, int calls) {
  const int n = rig.truth().n();
  rig.reset(Eigen::VectorXd::Zero(n));
  rig.setCommand(Eigen::VectorXd::Constant(n, 0.8));
  for (int i = 0; i < calls; ++i) rig.advance();
  return rig.q()[0];
}

int segments(int n, int calls) {
  const FingerModel f = uniformFinger(n);
  FingerData data(f);
  VirtualRig rig(f, VirtualRigConfig{});
  const double a = segmentsForwardDynamics(f, data, calls);
  const double b = segmentsRos2Steps(f, data, calls);
  const double c = segmentsRigPeriods(rig, calls);
  std::printf("segments %d: %d calls each (forward dynamics, ROS2 step, rig period of %d sub-steps)%s\n", n, calls,
              rig.substeps(), std::isfinite(a + b + c) ? "" : ", NON-FINITE STATE");
  return 0;
}

// --- the cases: setup, the run (repeated for a wall-clock median), a line that says it ran ---

double medianMs(const std::function<void()>& run, int repeats) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

void report(const char* name, double seconds, int repeats, double ms, const std::string& check) {
  std::printf("%s: %.1f s at 1 kHz, %s", name, seconds, check.c_str());
  if (repeats > 1) std::printf(", median wall time of %d: %.2f ms", repeats, ms);
  std::printf("\n");
}

SinusoidReference2 thesisAdaptiveFree() {  // q_d = 0.8 + 0.4 sin 2t on both segments
  return SinusoidReference2(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
}

ClosedLoopLog fingerAdaptive(double seconds, int repeats) {
  const FingerModel2 truth = FingerModel2::thesis(), est = estimateOf(truth);
  VirtualRig2 rig(truth, VirtualRigConfig{});
  AdaptiveSlidingController2 c(est, adaptiveGainsPreset<2>("normalised", est));
  const SinusoidReference2 ref = thesisAdaptiveFree();
  ClosedLoopLog log;
  const double ms = medianMs([&] { log = runFingerAdaptive(rig, c, ref, seconds); }, repeats);
  report("finger-adaptive", seconds, repeats, ms,
         "late RMSE " + std::to_string(lateRmse(log.q, log.jointReference())) + " rad");
  return log;
}

void fingerPid(double seconds, int repeats) {
  const FingerModel2 truth = FingerModel2::thesis(), est = estimateOf(truth);
  VirtualRig2 rig(truth, VirtualRigConfig{});
  PidController2 c(est.alpha);
  // the thesis PID reference: q_d1 = 0.8 + 0.4 sin 3t, q_d2 = 0.8 + 0.4 sin(3t + 1.57)
  const SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(3.0, 3.0), Vec2(0.0, 1.57));
  ClosedLoopLog log;
  const double ms = medianMs([&] { log = runFingerPid(rig, c, ref, seconds); }, repeats);
  report("finger-pid", seconds, repeats, ms, "late RMSE " + std::to_string(lateRmse(log.q, log.jointReference())) + " rad");
}

// Chapter 7's grasp on the virtual plant, as softgrip.experiments.chapter7.run_protocol(finger,
// "virtual") sets it up: 3 bar valves, the cameras, 0.3 N down on both tips from 1 s, the
// gripping spring's design stiffness, the start angles and grasp pressures it computes.
void grasp(double seconds, int repeats) {
  const FingerModel2 f = FingerModel2::thesis();
  GripperRigConfig cfg;
  for (int i = 0; i < 2; ++i) {
    VirtualRigConfig& c = cfg.finger[i];
    c.p_max = 3.0;
    c.camera.enabled = true;
    c.force.enabled = true;
    c.force.start = 1.0;
    c.force.force = Vec2(0.0, 0.3);
    c.seed = 71 + 101 * i;
  }
  GripperRig rig(f, f, cfg);
  ShapedLockedGains g = shapedLockedVirtualRigGains();
  g.p_max = 3.0;
  g.gripping_stiffness = 30.65625;  // chapter7.design_stiffness(): 50 g, friction 0.8, safety 2
  g.use_camera_tips = true;
  ShapedLockedController c(f, f, GripperFrame{}, g);
  const auto ref = thesisGraspReference();
  const Vec<4> q0(0.443794317, 1.768831205, 0.900782313, 0.727678575);  // grasp.start_angles
  const Vec<4> p0(0.920228639, 2.022103548, 1.391118341, 0.938323936);  // grasp.grasp_pressures
  GraspLog log;
  const double ms = medianMs([&] { log = runGrasp(rig, c, *ref, seconds, q0, p0); }, repeats);
  report("grasp", seconds, repeats, ms, log.dropped ? "object DROPPED" : "object held");
}

void cartesian(double seconds, int repeats) {
  const FingerModel2 truth = FingerModel2::thesis(), est = estimateOf(truth);
  VirtualRigConfig rc;
  rc.camera.enabled = true;
  VirtualRig2 rig(truth, rc);
  CartesianAdaptiveController2 c(est);  // the default gains: load observer on
  const Vec2 centre = tipFromLengths<2>(Vec2(0.9, 1.1), truth.length);
  const auto ref = ellipseTipReference(centre, Vec2(0.005, 0.005), Vec2(1.0, 1.0), Vec2(0.0, M_PI / 2));
  ClosedLoopLog log;
  const double ms = medianMs([&] { log = runCartesian(rig, c, *ref, seconds); }, repeats);
  report("cartesian", seconds, repeats, ms,
         "late tip RMSE " + std::to_string(1e3 * lateRmse(log.tip, log.reference.leftCols(2))) + " mm");
}

void plant(double seconds, int repeats) {
  const Eigen::MatrixXd P = fingerAdaptive(seconds, 1).p_cmd;  // the commands a closed loop sent
  VirtualRig2 rig(FingerModel2::thesis(), VirtualRigConfig{});
  double sink = 0.0;
  const double ms = medianMs([&] { sink = runPlantAlone(rig, P); }, repeats);
  report("plant", seconds, repeats, ms, std::isfinite(sink) ? "finite state" : "NON-FINITE STATE");
}

void ident(double seconds, int repeats) {
  const Eigen::MatrixXd P = fingerAdaptive(seconds, 1).p_cmd;
  const FingerModel2 f = FingerModel2::thesis();
  Eigen::MatrixXd q;
  const double ms = medianMs([&] { q = runIdentSimulation(f, P); }, repeats);
  report("ident", seconds, repeats, ms, q.allFinite() ? "finite angles" : "NON-FINITE ANGLES");
}

int usage() {
  std::fprintf(stderr, "usage: profile_runs finger-adaptive|finger-pid|grasp|cartesian|plant|ident [seconds] "
                       "[--repeat R]\n       profile_runs segments N [calls]\n");
  return 2;
}

}  // namespace profile

int main(int argc, char** argv) {
  using namespace profile;
  if (argc < 2) return usage();
  const std::string which = argv[1];
  if (which == "segments") {
    const int n = argc > 2 ? std::atoi(argv[2]) : 0;
    const int calls = argc > 3 ? std::atoi(argv[3]) : 1000;
    if (n < 1 || calls < 1) return usage();
    return segments(n, calls);
  }
  double seconds = 2.0;
  int repeats = 1;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeats = std::atoi(argv[++i]);
    } else {
      seconds = std::atof(argv[i]);
    }
  }
  if (!(seconds > 0.0) || repeats < 1) return usage();
  if (which == "finger-adaptive") fingerAdaptive(seconds, repeats);
  else if (which == "finger-pid") fingerPid(seconds, repeats);
  else if (which == "grasp") grasp(seconds, repeats);
  else if (which == "cartesian") cartesian(seconds, repeats);
  else if (which == "plant") plant(seconds, repeats);
  else if (which == "ident") ident(seconds, repeats);
  else return usage();
  return 0;
}
