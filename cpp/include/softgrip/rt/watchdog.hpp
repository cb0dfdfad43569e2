// Sensor watchdog: expires when no valid frame was fed for longer than the timeout.
// Times are monotonic nanoseconds (CLOCK_MONOTONIC); the watchdog does not read the clock
// itself so that it can be tested with synthetic time.
#pragma once

#include <cstdint>

namespace softgrip::rt {

class Watchdog {
 public:
  explicit Watchdog(std::int64_t timeout_ns) : timeout_ns_(timeout_ns) {}
  /// Arms the watchdog at time now (e.g. when the handshake completed).
  void arm(std::int64_t now_ns) { last_ns_ = now_ns; armed_ = true; }
  /// A valid frame arrived at now.
  void feed(std::int64_t now_ns) { last_ns_ = now_ns; }
  /// True if armed and more than the timeout has passed since the last feed.
  bool expired(std::int64_t now_ns) const { return armed_ && now_ns - last_ns_ > timeout_ns_; }
  std::int64_t sinceLastFeed(std::int64_t now_ns) const { return now_ns - last_ns_; }
  std::int64_t timeoutNs() const { return timeout_ns_; }

 private:
  std::int64_t timeout_ns_;
  std::int64_t last_ns_ = 0;
  bool armed_ = false;
};

}  // namespace softgrip::rt
