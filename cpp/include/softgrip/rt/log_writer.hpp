// The rig's record (docs/conventions.md section 5, columns: core/record_schema.hpp) written off
// the control thread: the loop pushes fixed-size rows into a lock-free SPSC ring; a logging
// thread drains it every few milliseconds and writes the CSV. The logging thread runs at normal
// priority (SCHED_OTHER, any CPU) even when the control thread that starts it is SCHED_FIFO. The file and its header block
// (schema version, layout, the run's settings, units) are written before the loop starts, so a
// bad path fails early. The controller's SignalSet values ride along in each row (a fixed-size
// array: the control thread copies, never allocates).
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "softgrip/core/controller_types.hpp"
#include "softgrip/core/record_schema.hpp"
#include "softgrip/rt/spsc_ring.hpp"

namespace softgrip::rt {

inline constexpr int kMaxLogSignals = record::kMaxSignals;
/// Segments a row carries (K * n of the record).
inline constexpr int kMaxLogSegments = record::kMaxSegments;
/// Reference values a row carries: a joint reference of every segment (3 per segment) is the most.
inline constexpr int kMaxLogReference = 3 * record::kMaxSegments;
/// Fingers whose camera tip a row carries.
inline constexpr int kMaxLogTips = kMaxFingers;

/// The rig's name for the record's reference space (the run a log is for).
using LogSpace = record::Space;

/// One control period, in the record's units (SI, pressure in bar, timing in microseconds).
/// Per-segment arrays are finger-major; only the first K * n entries are written.
struct LogRow {
  double t = 0;  ///< loop time since start [s]
  double q[kMaxLogSegments] = {}, p[kMaxLogSegments] = {}, p_cmd[kMaxLogSegments] = {};
  /// The reference in the order of ReferenceTraits<Reference>::write (record::referenceColumns).
  double reference[kMaxLogReference] = {};
  std::int32_t fault = 0;  ///< the controller's ControllerFault, 0 = none
  /// The camera tip the controller saw, per finger (LogWriter with record::kTipSample): capture
  /// time on the measurement clock [s], position [m] (0 when not valid: the record has no NaN).
  double tip_t[kMaxLogTips] = {}, tip_x[kMaxLogTips] = {}, tip_y[kMaxLogTips] = {};
  std::uint8_t tip_valid[kMaxLogTips] = {};
  std::uint32_t tip_seq[kMaxLogTips] = {};  ///< the tip source's sequence number
  double latency_us = 0;    ///< wake-up minus absolute deadline
  double exec_us = 0;       ///< wake-up to command sent
  double frame_age_us = 0;  ///< time since the newest valid sensor frame
  std::uint32_t board_time_us = 0;
  std::uint16_t seq = 0;    ///< sequence number of the sensor frame used
  std::uint8_t overrun = 0; ///< 1 if this period finished after the next deadline
  /// The controller's SignalSet values after its last step (held in periods without one).
  double signal[kMaxLogSignals] = {};
};

/// Copies a controller's signal values into a row (no allocation).
inline void copySignals(const SignalSet& s, LogRow& row) {
  const int n = s.size() < kMaxLogSignals ? s.size() : kMaxLogSignals;
  for (int i = 0; i < n; ++i) row.signal[i] = s[i];
}

/// A run's settings for the record's header: key, value (written as JSON strings).
using RecordSettings = std::vector<std::pair<std::string, std::string>>;

/// The layout of a rig run of a space: one finger of two segments (joint; tip with the camera
/// tip), or the gripper's two; always with the rig's timing columns.
record::Layout rigLayout(LogSpace space, const std::vector<std::string>& signal_names);

/// Takes every row the log thread writes, in that thread (never the control thread's):
/// LogWriter::attach. The live view's feed (RecordPublisher) is one.
class RowSink {
 public:
  virtual ~RowSink() = default;
  /// Row `index` (0-based: its data line in the log) as `n` values in the record's column order.
  virtual void row(std::uint64_t index, const double* values, std::size_t n) = 0;
  /// After each pass over the ring (every few milliseconds, rows or not).
  virtual void flush() = 0;
};

class LogWriter {
 public:
  /// Opens `path` for writing (empty: rows are counted and discarded) and writes the header
  /// block for `layout` (which must have record::kRigTiming: rows carry the loop's timing).
  /// @throw std::runtime_error naming the path if it cannot be created;
  ///        std::invalid_argument from record::columns() (before the file is created).
  LogWriter(const std::string& path, const record::Layout& layout, const RecordSettings& settings = {},
            std::size_t capacity_rows = 1 << 14);  // 16 s at 1 kHz, ~26 MB locked (1560-byte rows: 16 segments, 8 fingers' tips)
  /// The rig's layout for `space` (rigLayout()).
  explicit LogWriter(const std::string& path, const std::vector<std::string>& signal_names = {},
                     LogSpace space = LogSpace::Joint, std::size_t capacity_rows = 1 << 14)
      : LogWriter(path, rigLayout(space, signal_names), {}, capacity_rows) {}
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
  /// Hands every row from now on to `sink` as well, in the log thread (nullptr: none). The
  /// sink must outlive close(). The control thread's side (push) does not change.
  void attach(RowSink* sink) { sink_.store(sink, std::memory_order_release); }
  /// Drains the ring, flushes and closes the file; idempotent.
  void close();
  std::uint64_t written() const { return written_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }
  /// The header block and the column-name line (with its newline).
  const std::string& header() const { return header_; }
  /// The column names, in file order.
  const std::vector<std::string>& columnNames() const { return names_; }
  /// Number of controller signal columns (RigLoop::run checks the controller has as many).
  int signalCount() const { return static_cast<int>(layout_.signals.size()); }
  LogSpace space() const { return layout_.space; }
  const record::Layout& layout() const { return layout_; }
  /// A row's values in the record's column order (`out` has columnNames().size() entries).
  void values(const LogRow& r, double* out) const;
  /// The header block of a record (shared with other writers of the same CSV).
  static std::string headerBlock(const record::Layout& layout, const std::vector<record::Column>& cols,
                                 const RecordSettings& settings);

 private:
  void drain();
  void threadMain();
  SpscRing<LogRow> ring_;
  std::FILE* file_ = nullptr;
  record::Layout layout_;
  std::vector<std::string> names_;
  std::vector<double> scratch_;  // one row's values, in the log thread
  std::string header_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<RowSink*> sink_{nullptr};
  std::atomic<std::uint64_t> written_{0}, dropped_{0};
  bool closed_ = false;
};

}  // namespace softgrip::rt
