// The rig log (docs/conventions.md section 5) written off the control thread: the loop pushes fixed-size
// rows into a lock-free SPSC ring; a logging thread drains it every few milliseconds and
// writes CSV. The file is opened before the loop starts, so a bad path fails early.
// "Plus whatever else a controller logs": the controller's SignalSet values ride along in
// each row (a fixed-size array, so the control thread copies, never allocates), one column
// per signal, named `ctrl_<signal name>` in the header.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/rt/spsc_ring.hpp"

namespace softgrip::rt {

/// Most controller signals a log row carries (the adaptive-sliding controller has 15 for
/// two segments, the PID 8, the shaped-locked gripper controller 52). A controller with more
/// is refused when the log is opened.
inline constexpr int kMaxLogSignals = 64;

/// Segments a row carries: one finger's 2, or the gripper's 4 (finger 1 segment 1, segment 2,
/// finger 2 segment 1, segment 2), one per board channel pair.
inline constexpr int kMaxLogSegments = 4;
/// Values of the gripper reference (ReferenceTraits<GripperReference>::names()).
inline constexpr int kGripperReferenceValues = 12;

/// One control period (SI units, pressure in bar, timing in microseconds).
struct LogRow {
  double t = 0;                        ///< loop time since start [s]
  double p_cmd[kMaxLogSegments] = {}, p[kMaxLogSegments] = {}, q[kMaxLogSegments] = {};
  double qd[2] = {};
  double latency_us = 0;               ///< wake-up minus absolute deadline
  double exec_us = 0;                  ///< wake-up to command sent
  double frame_age_us = 0;             ///< time since the newest valid sensor frame
  std::uint32_t board_time_us = 0;
  std::uint16_t seq = 0;               ///< sequence number of the sensor frame used
  std::uint8_t overrun = 0;            ///< 1 if this period finished after the next deadline
  /// Fingertip runs only (LogSpace::Tip): the tip the controller saw - capture time on the
  /// measurement clock [s], position [m] (0 when not valid: the log format has no NaN),
  /// valid - and the tip reference x_d [m].
  double tip_t = 0, tip_x[2] = {0, 0};
  std::uint8_t tip_valid = 0;
  double xd[2] = {0, 0};
  /// Gripper runs only (LogSpace::Gripper): x_L, x_E and their derivatives, in the order of
  /// ReferenceTraits<GripperReference>::names() [m, m/s, m/s^2].
  double gripper_ref[kGripperReferenceValues] = {};
  /// The controller's SignalSet values after its last step (held in periods without one);
  /// the first LogWriter::signalCount() entries are logged.
  double signal[kMaxLogSignals] = {};
};

/// Copies a controller's signal values into a row (no allocation).
inline void copySignals(const SignalSet& s, LogRow& row) {
  const int n = s.size() < kMaxLogSignals ? s.size() : kMaxLogSignals;
  for (int i = 0; i < n; ++i) row.signal[i] = s[i];
}

/// The reference space of the run a log is for: joint (qd_1, qd_2 columns), fingertip
/// (tip_t, tip_x, tip_y, tip_valid, xd_1, xd_2 in their place, after seq) or the two-finger
/// gripper (four segments: p_cmd_i, p_i, q_i for i = 1..4, i.e. finger 1 segment 1, 2, finger 2
/// segment 1, 2; after seq the gripper reference's columns xL_ref ... ddyE_ref).
enum class LogSpace { Joint, Tip, Gripper };

class LogWriter {
 public:
  /// Opens `path` for writing (empty: rows are counted and discarded) and writes the header,
  /// with one column per controller signal (`signal_names`: the controller's
  /// `signals().names()`, see signalColumns()).
  /// @throw std::runtime_error naming the path if it cannot be created;
  ///        std::invalid_argument from signalColumns() (before the file is created).
  explicit LogWriter(const std::string& path, const std::vector<std::string>& signal_names = {},
                     std::size_t capacity_rows = 1 << 14)  // 16 s at 1 kHz, ~13 MB locked (808-byte rows)
      : LogWriter(path, signal_names, LogSpace::Joint, capacity_rows) {}
  LogWriter(const std::string& path, const std::vector<std::string>& signal_names, LogSpace space,
            std::size_t capacity_rows = 1 << 14);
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
  /// The CSV header line (with its newline).
  const std::string& header() const { return header_; }
  /// Number of controller signal columns (RigLoop::run checks the controller has as many).
  int signalCount() const { return signal_count_; }
  LogSpace space() const { return space_; }
  /// Column names for controller signals: `ctrl_` + the name, every character other than
  /// [A-Za-z0-9_] replaced by '_' (an empty name becomes `ctrl_signal_<i>`, 1-based), so the
  /// header stays plain CSV and cannot collide with the fixed columns.
  /// @throw std::invalid_argument if there are more than kMaxLogSignals names or two of
  ///        them give the same column.
  static std::vector<std::string> signalColumns(const std::vector<std::string>& names);

 private:
  void drain();
  void threadMain();
  SpscRing<LogRow> ring_;
  std::FILE* file_ = nullptr;
  std::string header_;
  int signal_count_ = 0;
  LogSpace space_ = LogSpace::Joint;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0}, dropped_{0};
  bool closed_ = false;
};

}  // namespace softgrip::rt
