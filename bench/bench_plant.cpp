// Plant-layer benchmark: the virtual rig's sample period and the ROS2 simulator used by
// identification, against the sub-stepped RK4 it replaces. Prints medians (not a test).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "softgrip/model/simulate_sampled.hpp"
#include "softgrip/plant/gripper_rig.hpp"
#include "softgrip/plant/virtual_rig.hpp"

using namespace softgrip;
using Clock = std::chrono::steady_clock;

template <class F>
double medianSeconds(F&& f, int repeats) {
  std::vector<double> t;
  for (int r = 0; r < repeats; ++r) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Median seconds of `repeats` runs of the rig through the commands P from rest.
template <class Rig>
double rigSeconds(Rig& rig, const Eigen::MatrixXd& P, int repeats) {
  return medianSeconds([&] {
    rig.reset(Eigen::VectorXd::Zero(2));
    for (Eigen::Index k = 0; k < P.rows(); ++k) {
      rig.setCommand(P.row(k).transpose());
      rig.advance();
    }
  }, repeats);
}

// The validation pressures: 10 s at 1 kHz.
Eigen::MatrixXd validationPressures(int samples) {
  Eigen::MatrixXd P(samples, 2);
  for (int k = 0; k < samples; ++k) {
    const double t = k * 1e-3;
    P(k, 0) = 0.8 + 0.4 * std::sin(3 * t);
    P(k, 1) = 0.8 + 0.4 * std::sin(3 * t + 1.57);
  }
  return P;
}

void printVirtualRigs(const FingerModel2& model, const Eigen::MatrixXd& P) {
  const double samples = double(P.rows());
  VirtualRigConfig cfg;
  VirtualRig2 rig(model, cfg);
  const double rig_s = rigSeconds(rig, P, 5);
  std::printf("VirtualRig2::advance (1 ms, %d ROS2 steps): %.0f ns per sample, %.0fx real time\n",
              rig.substeps(), 1e9 * rig_s / samples, 1e-3 * samples / rig_s);
  VirtualRig rig_dyn(model.cast<Dynamic>(), cfg);  // what the N = 2 fast path saves
  const double dyn_s = rigSeconds(rig_dyn, P, 5);
  std::printf("VirtualRig::advance, N dynamic (the same finger): %.0f ns per sample (%.2fx the fixed-size rig)\n",
              1e9 * dyn_s / samples, dyn_s / rig_s);
  cfg.obstacle.enabled = true;
  VirtualRig2 rig_c(model, cfg);
  const double rigc_s = rigSeconds(rig_c, P, 5);
  std::printf("VirtualRig2::advance with obstacle (%d sub-steps): %.0f ns per sample, %.0fx real time\n",
              rig_c.substeps(), 1e9 * rigc_s / samples, 1e-3 * samples / rigc_s);
  VirtualRigConfig rk_cfg;
  rk_cfg.integrator = Method::Rk4;  // the reference integrator, for the ratio
  VirtualRig2 rig_rk(model, rk_cfg);
  const double rk_s = rigSeconds(rig_rk, P, 3);
  std::printf("VirtualRig2::advance, RK4 (%d sub-steps): %.0f ns per sample, %.0fx real time (%.1fx the ROS2 rig's time)\n",
              rig_rk.substeps(), 1e9 * rk_s / samples, 1e-3 * samples / rk_s, rk_s / rig_s);
}

void printSimulators(const FingerModel2& model, const Eigen::MatrixXd& P) {
  const double samples = double(P.rows());
  const Vec<2> q0(0.3, 0.3), dq0 = Vec<2>::Zero();
  for (int ss : {1, 2}) {
    const double s = medianSeconds([&] { simulateSampled<2>(model, q0, dq0, P, 1e-3, ss); }, 7);
    std::printf("simulateSampled (%d step/ms): %.0f ns per sample, %.0fx real time\n", ss,
                1e9 * s / samples, 1e-3 * samples / s);
  }
  const int sub = rk4Substeps(model, Vec<2>::Zero().eval(), 1e-3);
  const double rk = medianSeconds([&] {
    simulateOpenLoop<2>(model, q0, dq0, P, Eigen::MatrixXd(), 1e-3, 0, Method::Rk4);
  }, 5);
  std::printf("simulateOpenLoop RK4 (%d sub-steps/ms): %.0f ns per sample, %.0fx real time\n", sub,
              1e9 * rk / samples, 1e-3 * samples / rk);
}

// The two-finger gripper holding the 20 g square (thesis chapter 7's grasp at ~82 mm): the
// fingers start settled against a wall where the object's faces are.
void printGripper(const FingerModel2& model, int samples) {
  const Vec<2> p0(1.0, 1.5);
  VirtualRigConfig wall;
  wall.obstacle.enabled = true;
  wall.obstacle.point = Vec2(0.09, 0.0);
  wall.obstacle.stiffness = 2000.0;
  wall.obstacle.damping = 2.0;
  VirtualRig2 lone(model, wall);
  lone.reset(Vec<2>::Zero(), p0);
  for (int k = 0; k < 3000; ++k) lone.advance();
  const Vec<4> q_grasp = (Vec<4>() << lone.q(), lone.q()).finished();
  const Vec<4> p_grasp = (Vec<4>() << p0, p0).finished();
  GripperRig grip(model, model, GripperRigConfig{});
  bool dropped = false;
  const double g_s = medianSeconds([&] {
    grip.reset(q_grasp, Vec3(0.0, lone.tip().y(), 0.0), p_grasp);
    for (int k = 0; k < samples; ++k) {
      const double s = 0.2 * std::sin(3e-3 * k);  // lifts and lowers the object, keeping the grip
      grip.setCommand(p_grasp + Vec<4>(0.3 * s, s, 0.3 * s, s));
      grip.advance();
    }
    dropped = dropped || grip.dropped();
  }, 5);
  std::printf("GripperRig::advance (1 ms, 2 fingers + object, %d sub-steps%s): %.0f ns per sample, %.0fx real time\n",
              grip.substeps(), dropped ? ", OBJECT DROPPED" : "", 1e9 * g_s / samples, 1e-3 * samples / g_s);
}

int main() {
  const FingerModel2 model = FingerModel2::thesis();
  const int samples = 10000;  // 10 s at 1 kHz
  const Eigen::MatrixXd P = validationPressures(samples);
  printVirtualRigs(model, P);
  printSimulators(model, P);
  printGripper(model, samples);
  return 0;
}
