// The rig log (DESIGN.md section 6) written off the control thread: the loop pushes fixed-size
// rows into a lock-free SPSC ring; a logging thread drains it every few milliseconds and
// writes CSV. The file is opened before the loop starts, so a bad path fails early.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>

#include "softgrip/rt/spsc_ring.hpp"

namespace softgrip::rt {

/// One control period (SI units, pressure in bar, timing in microseconds).
struct LogRow {
  double t = 0;                        ///< loop time since start [s]
  double p_cmd[2] = {}, p[2] = {}, q[2] = {}, qd[2] = {};
  double latency_us = 0;               ///< wake-up minus absolute deadline
  double exec_us = 0;                  ///< wake-up to command sent
  double frame_age_us = 0;             ///< time since the newest valid sensor frame
  std::uint32_t board_time_us = 0;
  std::uint16_t seq = 0;               ///< sequence number of the sensor frame used
  std::uint8_t overrun = 0;            ///< 1 if this period finished after the next deadline
};

class LogWriter {
 public:
  /// Opens `path` for writing (empty: rows are counted and discarded).
  /// @throw std::runtime_error naming the path if it cannot be created.
  LogWriter(const std::string& path, std::size_t capacity_rows = 1 << 16);
  ~LogWriter();
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  /// Control thread: never blocks, never allocates. False if the ring was full (row lost,
  /// counted in dropped()).
  bool push(const LogRow& r) {
    if (ring_.push(r)) return true;
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  /// Drains the ring, flushes and closes the file; idempotent.
  void close();
  std::uint64_t written() const { return written_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }
  static const char* header();

 private:
  void drain();
  void threadMain();
  SpscRing<LogRow> ring_;
  std::FILE* file_ = nullptr;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0}, dropped_{0};
  bool closed_ = false;
};

}  // namespace softgrip::rt
