// The host clock the rig loop runs on. The loop owns time (libfranka): its deadlines, the
// watchdog and the supervisor's slope limit are measured on this clock and never on anything
// the board sends. On the rig it is CLOCK_MONOTONIC; tests substitute a clock that they step
// themselves, so a scripted board can be played against the real loop faster than real time
// and with host stalls placed where the test wants them.
#pragma once

#include <cstdint>

#include "softgrip/io/monotonic_clock.hpp"

namespace softgrip::rt {

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  virtual std::int64_t nowNs() = 0;
  /// Returns at or after the absolute time t_ns.
  virtual void sleepUntilNs(std::int64_t t_ns) = 0;
};

/// CLOCK_MONOTONIC and clock_nanosleep(TIMER_ABSTIME): the rig's clock.
class MonotonicLoopClock final : public LoopClock {
 public:
  std::int64_t nowNs() override { return io::monotonicNs(); }
  void sleepUntilNs(std::int64_t t_ns) override { io::sleepUntilNs(t_ns); }
};

/// A clock that only moves when the loop sleeps: sleepUntilNs(t) sets now to t plus the
/// lateness the test scheduled for that wake-up (a host stall), so every period has a known
/// host time. Not thread-safe; for tests and scripted replays.
class SteppedClock final : public LoopClock {
 public:
  explicit SteppedClock(std::int64_t start_ns = 1'000'000'000) : now_(start_ns) {}
  std::int64_t nowNs() override { return now_; }
  void sleepUntilNs(std::int64_t t_ns) override {
    const std::int64_t late = wake_ < n_late_ ? late_[wake_] : 0;
    ++wake_;
    if (t_ns > now_) now_ = t_ns;
    now_ += late;
  }
  /// Lateness [ns] of the first n wake-ups (the array must outlive the clock's use).
  void setLateness(const std::int64_t* late_ns, std::int64_t n) { late_ = late_ns, n_late_ = n; }
  /// Moves time on by dt (e.g. a test's own waiting outside of sleeps).
  void advance(std::int64_t dt_ns) { now_ += dt_ns; }

 private:
  std::int64_t now_;
  const std::int64_t* late_ = nullptr;
  std::int64_t n_late_ = 0, wake_ = 0;
};

}  // namespace softgrip::rt
