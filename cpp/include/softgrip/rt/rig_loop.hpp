// The 1 kHz rig loop (libfranka's robot.control()): it owns time and the link, the
// controller is the same ControllerT<2> object used in simulation. Per period, on an
// absolute CLOCK_MONOTONIC deadline:
//   read every pending frame (newest valid sensor frame wins) -> watchdog -> calibrate ->
//   check readings -> controller.step() -> supervisor (clamp, rate limit) -> valve command
//   -> log row into the lock-free ring.
// No heap allocation and no disk I/O happen in the loop (tests/cpp/io/test_rig_loop.cpp
// checks the allocation count does not grow with the number of periods).
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "softgrip/control/controller.hpp"
#include "softgrip/io/calibration.hpp"
#include "softgrip/io/errors.hpp"
#include "softgrip/io/transport.hpp"
#include "softgrip/rt/log_writer.hpp"
#include "softgrip/rt/timing_stats.hpp"

namespace softgrip::rt {

struct RigLoopConfig {
  double rate_hz = 1000.0;             ///< control rate
  double watchdog_s = 0.020;           ///< max time without a valid sensor frame
  double handshake_timeout_s = 1.0;    ///< max wait for the board's HelloAck
  double rate_limit_bar_per_s = 20.0;  ///< max command slope per channel
  io::SegmentCalibration segment[2];
};

/// Reference trajectory: fills r for loop time t [s]. Must not allocate.
using ReferenceFn = std::function<void(double t, ReferenceT<2>& r)>;

enum class Fault { None, Transport, Protocol, Version, Watchdog, Sensor };
const char* faultName(Fault f);

struct RunSummary {
  std::int64_t periods = 0, overruns = 0;
  std::int64_t periods_skipped = 0;  ///< deadlines dropped after overruns (wall time kept)
  std::int64_t jitter_median_ns = 0, jitter_p99_ns = 0, jitter_max_ns = 0;
  std::int64_t exec_max_ns = 0;
  std::uint64_t frames_ok = 0, frames_lost = 0, frames_rejected = 0, version_mismatches = 0;
  std::uint64_t stale_periods = 0;  ///< periods without a new sensor frame (measurement held)
  std::uint64_t tx_dropped = 0, log_rows = 0, log_dropped = 0;
  long commands_clamped = 0;
  Fault fault = Fault::None;
  std::string fault_message;
  bool vent_sent = false, vent_confirmed = false;
  double vent_after_fault_ms = -1;  ///< fault detected -> Vent written
  std::string report() const;       ///< the human-readable end-of-run summary
};

class RigLoop {
 public:
  RigLoop(io::Transport& link, const RigLoopConfig& cfg, LogWriter& log);

  /// Handshake, then runs until `duration_s` (<= 0: forever) or until `stop` becomes true,
  /// then vents. Every path out of run() - normal, stop, fault or exception - vents first.
  /// @throw io::VersionMismatch (refused to start), io::ProtocolError, io::TransportError,
  ///        io::WatchdogTimeout, io::SensorFault. summary() is valid afterwards either way.
  ///        std::invalid_argument, before anything is sent, if the log was not opened for
  ///        the controller's signals (LogWriter(path, controller.signals().names())).
  void run(ControllerT<2>& controller, const ReferenceFn& reference, double duration_s,
           const std::atomic<bool>& stop);

  const RunSummary& summary() const { return summary_; }
  /// Sends Vent + zero valve command (three times: one corrupt frame must not keep a chamber
  /// pressurised) and waits up to 100 ms for the board to report kValvesVented.
  void vent();

 private:
  bool handshake(const std::atomic<bool>& stop);  ///< false if stopped first
  void loop(ControllerT<2>& controller, const ReferenceFn& reference, double duration_s,
            const std::atomic<bool>& stop);
  void finishSummary();

  io::Transport& link_;
  RigLoopConfig cfg_;
  LogWriter& log_;
  TimingStats timing_;
  RunSummary summary_;
  std::uint16_t tx_seq_ = 0;
  std::int64_t fault_ns_ = 0;
  bool handshake_done_ = false;
};

}  // namespace softgrip::rt
