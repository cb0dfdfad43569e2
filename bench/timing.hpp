// A small benchmark harness: time `batch` calls of a function, repeat, report the median and
// the spread per call. Medians because these machines are shared and noisy.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace softgrip::bench {

/// Keep the compiler from optimising a value away.
template <class T>
inline void doNotOptimize(T const& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

struct Stats {
  double median_ns, p10_ns, p90_ns;
};

template <class F>
Stats timePerCall(F&& f, int batch = 1000, int repeats = 31) {
  std::vector<double> per_call;
  per_call.reserve(repeats);
  for (int w = 0; w < batch; ++w) f();  // warm-up
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < batch; ++i) f();
    const auto t1 = std::chrono::steady_clock::now();
    per_call.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / batch);
  }
  std::sort(per_call.begin(), per_call.end());
  return {per_call[repeats / 2], per_call[repeats / 10], per_call[repeats - 1 - repeats / 10]};
}

inline void report(const char* name, const Stats& s, double target_ns = 0) {
  std::printf("%-52s %10.1f ns  (p10 %8.1f, p90 %8.1f)", name, s.median_ns, s.p10_ns, s.p90_ns);
  if (target_ns > 0) std::printf("  target <= %.0f ns: %s", target_ns, s.median_ns <= target_ns ? "met" : "MISSED");
  std::printf("\n");
}

}  // namespace softgrip::bench
