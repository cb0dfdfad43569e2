// CLOCK_MONOTONIC in integer nanoseconds, and sleeping until an absolute deadline on it: the
// time base of the real-time loop, the board emulator and the transports' timeouts.
#pragma once

#include <time.h>

#include <cerrno>
#include <cstdint>

namespace softgrip::io {

inline std::int64_t monotonicNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

/// Sleep until t_ns on CLOCK_MONOTONIC (absolute deadline: no drift); resumes after signals.
inline void sleepUntilNs(std::int64_t t_ns) {
  const timespec ts{static_cast<time_t>(t_ns / 1000000000), static_cast<long>(t_ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace softgrip::io
