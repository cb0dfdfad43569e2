// Control-layer benchmarks (not tests): median time of one controller step, and of a 20 s
// closed-loop run at 1 kHz on the virtual rig and on the ideal (exact, noise-free) rig.
// Run: cmake --build build --target bench_control && ./build/bench/bench_control
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <vector>

#include "softgrip/control.hpp"
#include "softgrip/control/shaped_locked_controller.hpp"
#include "softgrip/plant/ideal_rig.hpp"
#include "softgrip/plant/virtual_rig.hpp"

using namespace softgrip;
using Clock = std::chrono::steady_clock;

namespace {

double medianOf(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Median over `batches` of the mean time per step [ns] of a controller stepped through the
// prepared measurements and references (any reference space).
template <class Controller, class Measurement, class Reference>
double timedSteps(Controller& c, const std::vector<Measurement>& ms, const std::vector<Reference>& rs, int batches) {
  c.reset(ms[0]);
  std::vector<double> per_step;
  double sink = 0.0;  // keeps the steps from being optimised away
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < ms.size(); ++k) sink += c.step(1e-3, ms[k], rs[k])[0];
    const auto t1 = Clock::now();
    per_step.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / double(ms.size()));
  }
  if (sink == 42.0) std::puts("");
  return medianOf(per_step);
}

// Median over `batches` of the mean time per step of `per_batch` steps [ns], a two-segment
// finger at either instantiation (N = 2 or Dynamic).
template <int N>
double stepNanoseconds(ControllerT<N>& c, int batches = 200, int per_batch = 1000) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.003);
  SinusoidReferenceT<N> ref(Vec<N>(Vec2(0.8, 0.8)), Vec<N>(Vec2(0.4, 0.4)), Vec<N>(Vec2(2.0, 2.0)), Vec<N>(Vec2::Zero()));
  std::vector<MeasurementT<N>> ms(per_batch);
  std::vector<ReferenceT<N>> rs(per_batch);
  for (int k = 0; k < per_batch; ++k) {
    rs[k] = ref.at(k * 1e-3);
    ms[k].t = k * 1e-3;
    ms[k].q = rs[k].q + Vec<N>(Vec2(noise(rng), noise(rng)));
    ms[k].p = Vec<N>(Vec2(0.8, 0.8));
    ms[k].dq = Vec<N>(Vec2::Zero());
  }
  return timedSteps(c, ms, rs, batches);
}

// The same for a fingertip controller, on a reachable ellipse with a 60 Hz camera sample.
double tipStepNanoseconds(TipControllerT<2>& c, int batches = 200, int per_batch = 1000) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.003);
  const Vec2 centre = tipFromLengths<2>(Vec2(0.9, 1.1), Vec2(0.067, 0.077));
  const auto ref = ellipseTipReference(centre, Vec2(0.005, 0.005), Vec2(1.0, 1.0), Vec2(0.0, 1.57));
  std::vector<MeasurementT<2>> ms(per_batch);
  std::vector<TipReference> rs(per_batch);
  for (int k = 0; k < per_batch; ++k) {
    rs[k] = ref->at(k * 1e-3);
    ms[k].t = k * 1e-3;
    ms[k].q = Vec2(0.9 + 0.1 * std::sin(k * 1e-3), 1.1) + Vec2(noise(rng), noise(rng));
    ms[k].p = Vec2(0.8, 0.8);
    ms[k].tips[0] = {std::floor(k / 17) * 0.017, rs[k].x, true, std::uint32_t(k / 17)};
  }
  return timedSteps(c, ms, rs, batches);
}

// The same for the two-finger shaped-locked controller on the thesis path (eqs. 6-64, 6-65),
// both camera tips at 60 Hz when `camera`.
double gripperStepNanoseconds(GripperControllerT& c, bool camera, int batches = 200, int per_batch = 1000) {
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::vector<MeasurementT<4>> ms(per_batch);
  std::vector<GripperReference> rs(per_batch);
  for (int k = 0; k < per_batch; ++k) {
    const double t = k * 1e-3, s = std::sin(3 * t), co = std::cos(3 * t);
    rs[k].xL = Vec2(0.010 + 0.010 * s, 0.081 - 0.017 * s);
    rs[k].dxL = Vec2(0.030 * co, -0.051 * co);
    rs[k].ddxL = Vec2(-0.090 * s, 0.153 * s);
    rs[k].xE = Vec2(0.020, 0.0);
    ms[k].t = t;
    ms[k].q = Eigen::Vector4d(0.6, 1.4, 0.9, 0.6) + 0.1 * s * Eigen::Vector4d::Ones();
    for (int i = 0; i < 4; ++i) ms[k].q[i] += noise(rng);
    ms[k].p = Eigen::Vector4d::Constant(0.8);
    ms[k].dq = Eigen::Vector4d::Zero();
    if (camera) {
      ms[k].tips[0] = {std::floor(k / 17) * 0.017, Vec2(rs[k].xL + 0.5 * rs[k].xE), true, std::uint32_t(k / 17)};
      ms[k].tips[1] = {std::floor(k / 17) * 0.017, Vec2(rs[k].xL - 0.5 * rs[k].xE), true, std::uint32_t(k / 17)};
    }
  }
  return timedSteps(c, ms, rs, batches);
}

template <class Rig>
double closedLoopMilliseconds(Rig& rig, ControllerT<2>& c, const ReferenceGenerator2& ref,
                              int repeats, double* rmse = nullptr) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const ClosedLoopLog log = simulateClosedLoop<2>(rig, c, ref, 20.0, Vec2(0.0, 0.0));
    const auto t1 = Clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (rmse) *rmse = std::sqrt((log.q - log.jointReference()).bottomRows(15000).col(0).squaredNorm() / 15000);
  }
  return medianOf(ms);
}

// Bending-angle steps, with the Dynamic instantiation of the same controllers beside the
// fixed-size one (what the bindings' N = 2 fast path buys).
void printJointSteps(const FingerModel2& estimate, PidController2& pid, AdaptiveSlidingController2& ada) {
  std::printf("controller step (median of 200 x 1000 steps):\n");
  std::printf("  pid               %8.1f ns\n", stepNanoseconds(pid));
  std::printf("  adaptive_sliding  %8.1f ns  (thesis preset)\n", stepNanoseconds(ada));
  AdaptiveSlidingController2 ada_n(estimate, adaptiveGainsPreset<2>("normalised", estimate));
  std::printf("  adaptive_sliding  %8.1f ns  (normalised preset: composite law, valve-lag lead and estimate)\n",
              stepNanoseconds(ada_n));
  const FingerModelT<Dynamic> estimate_n = estimate.cast<Dynamic>();
  PidControllerT<Dynamic> pid_dyn(estimate_n.alpha);
  AdaptiveSlidingControllerT<Dynamic> ada_dyn(estimate_n);
  std::printf("  pid               %8.1f ns  (N dynamic, the same two segments)\n", stepNanoseconds(pid_dyn));
  std::printf("  adaptive_sliding  %8.1f ns  (N dynamic, thesis preset)\n", stepNanoseconds(ada_dyn));
}

void printTipSteps(const FingerModel2& estimate) {
  CartesianAdaptiveGains with_load;
  with_load.observer.compliance = Vec2(2.0, 3.0);  // chapter 6's identified compliance
  CartesianAdaptiveController2 cart(estimate, with_load);
  CartesianAdaptiveGains gradient;
  gradient.load_observer = false;
  CartesianAdaptiveController2 cart_gradient(estimate, gradient);
  CartesianFlController2 cart_fl(estimate);
  CartesianAdaptiveGains with_bias = with_load;
  with_bias.torque_gain = Eigen::VectorXd::Constant(1, 0.05);  // the 5 mm step's (docs/control.md)
  CartesianAdaptiveController2 cart_bias(estimate, with_bias);
  std::printf("  cartesian_adaptive %7.1f ns  (load observer, compliance (2, 3) rad/(N m), 60 Hz camera)\n",
              tipStepNanoseconds(cart));
  std::printf("  cartesian_adaptive %7.1f ns  (the same with the joint torque bias, torque_gain 0.05)\n",
              tipStepNanoseconds(cart_bias));
  std::printf("  cartesian_adaptive %7.1f ns  (gradient length law: load_observer false)\n",
              tipStepNanoseconds(cart_gradient));
  std::printf("  cartesian_fl       %7.1f ns\n", tipStepNanoseconds(cart_fl));
}

void printGripperSteps(const FingerModel2& estimate) {
  ShapedLockedGains g;
  ShapedLockedController grip(estimate, estimate, GripperFrame{}, g);
  g.use_camera_tips = true;
  ShapedLockedController grip_cam(estimate, estimate, GripperFrame{}, g);
  std::printf("  shaped-locked      %7.1f ns  (two fingers, angles only)\n", gripperStepNanoseconds(grip, false));
  ShapedLockedGains gr;
  gr.regulate_squeeze = true;
  ShapedLockedController grip_law(estimate, estimate, GripperFrame{}, gr);
  std::printf("  shaped-locked      %7.1f ns  (two fingers, grip-force law: regulate_squeeze)\n",
              gripperStepNanoseconds(grip_law, false));
  gr.sequence.enabled = true;  // the grasp made: the sequence's decision on top of the law
  ShapedLockedController grip_seq(estimate, estimate, GripperFrame{}, gr);
  std::printf("  shaped-locked      %7.1f ns  (two fingers, grip-force law and the grasp sequence)\n",
              gripperStepNanoseconds(grip_seq, false));
  gr.slip.enabled = true;  // the slip detector on the law's target
  ShapedLockedController grip_slip(estimate, estimate, GripperFrame{}, gr);
  std::printf("  shaped-locked      %7.1f ns  (two fingers, grip-force law, sequence and slip detector)\n",
              gripperStepNanoseconds(grip_slip, false));
  std::printf("  shaped-locked      %7.1f ns  (two fingers, camera tips, length adaptation)\n",
              gripperStepNanoseconds(grip_cam, true));
}

void printClosedLoops(const FingerModel2& truth, PidController2& pid, AdaptiveSlidingController2& ada) {
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
  std::printf("20 s closed loop at 1 kHz (median of 5 runs):\n");
  VirtualRigConfig free_cfg;
  VirtualRig2 rig_free(truth, free_cfg);
  VirtualRigConfig con_cfg;
  con_cfg.obstacle.enabled = true;
  VirtualRig2 rig_con(truth, con_cfg);
  IdealRig2 ideal(truth);
  IdealRigConfig ros2_cfg;
  ros2_cfg.integrator = Method::Ros2;
  IdealRig2 ideal_ros2(truth, ros2_cfg);
  for (ControllerT<2>* c : {static_cast<ControllerT<2>*>(&pid), static_cast<ControllerT<2>*>(&ada)}) {
    double e = 0.0;
    const double t_free = closedLoopMilliseconds(rig_free, *c, ref, 5, &e);
    std::printf("  %-16s virtual rig, free        %7.1f ms  (%d ROS2 steps/period, %5.0fx real time)\n",
                c->name().c_str(), t_free, rig_free.substeps(), 20000.0 / t_free);
    const double t_con = closedLoopMilliseconds(rig_con, *c, ref, 5);
    std::printf("  %-16s virtual rig, obstacle    %7.1f ms  (%d ROS2 steps/period)\n",
                c->name().c_str(), t_con, rig_con.substeps());
    const double t_ideal = closedLoopMilliseconds(ideal, *c, ref, 5);
    std::printf("  %-16s ideal rig                %7.1f ms  (%d RK4 sub-steps/period)\n",
                c->name().c_str(), t_ideal, ideal.substeps());
    const double t_ros2 = closedLoopMilliseconds(ideal_ros2, *c, ref, 5);
    std::printf("  %-16s ideal rig, ROS2          %7.1f ms  (%d ROS2 step/period)\n",
                c->name().c_str(), t_ros2, ideal_ros2.substeps());
  }
}
}  // namespace

int main() {
  const FingerModel2 truth = FingerModel2::thesis();
  FingerModel2 estimate = truth;
  estimate.mass *= 0.7;
  estimate.stiffness *= 0.7;
  estimate.damping *= 0.7;
  PidController2 pid(truth.alpha);
  AdaptiveSlidingController2 ada(estimate);
  printJointSteps(estimate, pid, ada);
  printTipSteps(estimate);
  printGripperSteps(estimate);
  printClosedLoops(truth, pid, ada);
  return 0;
}
