// Model-layer benchmark: M, C, G, J, dJ together; forward dynamics; one RK4 and one ROS2 step;
// 10 s of simulation at 1 kHz. Fixed-size (N = 2) and dynamic-size paths side by side.
// Run: build/bench/bench_model
#include <cstdio>

#include "softgrip/model.hpp"
#include "timing.hpp"

using namespace softgrip;
using bench::doNotOptimize;
using bench::report;
using bench::timePerCall;

template <int N>
void run(const char* label) {
  const auto model = FingerModelT<N>::thesis();
  FingerDataT<N> data(model);
  Vec<N> q(2), dq(2), p(2);
  q << 0.6, 0.9;
  dq << 0.5, -0.3;
  p << 1.0, 0.8;
  char name[96];

  std::snprintf(name, sizeof name, "[%s] M, C, G, J, dJ (computeDynamics)", label);
  report(name, timePerCall([&] {
           q[0] += 1e-12;  // defeat hoisting
           computeDynamics(model, data, q, dq);
           doNotOptimize(data.C(0, 0));
         }), 250);

  std::snprintf(name, sizeof name, "[%s] forward dynamics", label);
  report(name, timePerCall([&] {
           q[0] += 1e-12;
           doNotOptimize(forwardDynamics(model, data, q, dq, p)[0]);
         }));

  Rk4T<N> rk4(2);
  FingerStateT<N> x{q, dq};
  std::snprintf(name, sizeof name, "[%s] one RK4 step", label);
  report(name, timePerCall([&] {
           rk4.step(model, data, x, p, Vec2::Zero(), 1e-5);
           doNotOptimize(x.q[0]);
         }), 1500);

  Ros2T<N> ros2(2);
  std::snprintf(name, sizeof name, "[%s] one ROS2 step", label);
  report(name, timePerCall([&] {
           ros2.step(model, data, x, p, Vec2::Zero(), 1e-3);
           doNotOptimize(x.q[0]);
         }));

  const Eigen::MatrixXd P = Eigen::MatrixXd::Constant(10000, 2, 1.0), none;
  for (Method m : {Method::Ros2, Method::Rk4}) {
    std::snprintf(name, sizeof name, "[%s] simulate 10 s at 1 kHz, %s (default sub-steps)", label,
                  m == Method::Rk4 ? "RK4" : "ROS2");
    const auto s = timePerCall([&] {
      doNotOptimize(simulateOpenLoop<N>(model, q, dq, P, none, 1e-3, 0, m).q(0, 0));
    }, 1, m == Method::Rk4 ? 5 : 15);
    std::printf("%-52s %10.2f ms  (x%.0f real time)\n", name, s.median_ns * 1e-6, 10.0 / (s.median_ns * 1e-9));
  }
  std::printf("[%s] RK4 sub-steps per 1 ms for the thesis finger: %d\n", label,
              rk4Substeps(model, q, 1e-3));
}

int main() {
  run<2>("N=2 fixed");
  run<Dynamic>("N=dynamic");
  return 0;
}
