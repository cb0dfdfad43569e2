// The 1 kHz rig loop (libfranka's robot.control()): it owns time and the link, the
// controller is the same object used in simulation, of any reference space and K it declares:
// bending angles of one finger (ControllerT<2>) or of a hand's K fingers (ControllerT<Dynamic>,
// control/fingerwise_controller.hpp), the fingertip (TipControllerT<2>) or the two-finger
// gripper (GripperControllerT, four segments). One run() serves them all; what a run needs
// (its log's space and layout, its segments' channels, a tip source) follows from the
// controller's reference space and fingers. With a tip source (setTipSource: the UDP tip
// stream of docs/protocol.md, one tip per finger) the loop drains it each period, hands each
// finger's newest tip to the controller in m.tips[f] and runs the tip watchdog over every
// finger (docs/rig.md, "Tip source"). Per period, on an
// absolute deadline of the host clock (CLOCK_MONOTONIC on the rig):
//   readBoard (every pending message through FrameAdmission; the newest admitted sensor
//   frame wins) -> watchdog -> judgeReading (calibrate, check) -> frameTiming (the
//   controller's dt and time) -> commandPeriod (the ControlPeriodT that simulation runs too:
//   reference, controller.step(), supervisor with its slope limit on host time; valve
//   command) -> log row into the lock-free ring -> next deadline.
// Nothing the board sends steers the host's time: the watchdog and the slope limit run on
// the host clock, and the controller's dt (board time between the frames it steps on, its
// sampling interval) is bounded by admission and by the watchdog (docs/rig.md, "Time").
// No heap allocation and no disk I/O happen in the loop, and per period the loop makes only
// the link's reads and its command write, the tip stream's non-blocking recv and the sleep to
// the next deadline (tests/cpp/rt/test_rt_discipline.cpp counts its system calls with seccomp
// and its allocations, period by period).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "softgrip/control/controller.hpp"
#include "softgrip/io/calibration.hpp"
#include "softgrip/io/errors.hpp"
#include "softgrip/io/tip_receiver.hpp"
#include "softgrip/io/transport.hpp"
#include "softgrip/rt/errors.hpp"
#include "softgrip/rt/frame_admission.hpp"
#include "softgrip/rt/log_writer.hpp"
#include "softgrip/rt/loop_clock.hpp"
#include "softgrip/rt/supervisor.hpp"
#include "softgrip/rt/timing_stats.hpp"
#include "softgrip/rt/watchdog.hpp"

namespace softgrip::rt {

struct RigLoopConfig {
  double rate_hz = 1000.0;             ///< control rate
  double watchdog_s = 0.020;           ///< max time without a valid sensor frame
  double handshake_timeout_s = 1.0;    ///< max wait for the board's HelloAck
  double rate_limit_bar_per_s = 20.0;  ///< max command slope per channel, on host time
  /// Board messages refused for their seq or board time (duplicates, replays, reordered,
  /// a clock that stands still, steps back or jumps) tolerated per run; one more is a
  /// ProtocolError.
  int max_out_of_sequence = 10;
  /// Every segment the loop's controllers drive, in their segment order (finger-major): 0-1
  /// one finger, 0-3 the gripper, 0 .. K n - 1 a hand of K fingers of n segments. Each maps to
  /// board channels below the board's counts (HelloAck; at most io::kMaxChannels).
  static constexpr int kMaxSegments = io::kMaxChannels;
  io::SegmentCalibration segment[kMaxSegments];
  /// Tip watchdog (used only with a tip source): the newest valid tip may be at most
  /// tip_max_age_s old (host clock, capture time to now); beyond it, tip_on_stale.
  double tip_max_age_s = 0.100;
  enum class TipStaleReaction { Vent, Hold } tip_on_stale = TipStaleReaction::Vent;
};

/// T as written, in a context where a template argument is not deduced (the reference
/// function's type follows from the controller's, so a lambda can be passed for it).
template <class T>
struct NotDeduced {
  using type = T;
};

/// How a run goes: how many fingers, for how long, and what stops it.
struct RunOptions {
  /// The hand's fingers K; 0: the controller's own (ControllerForT::fingers()). A K the
  /// controller does not declare is refused (std::invalid_argument).
  int fingers = 0;
  double duration_s = -1;  ///< <= 0: until stopped (or a fault)
  /// Becomes true to end the run (it is vented first); nullptr: only duration_s ends it.
  const std::atomic<bool>* stop = nullptr;
};

/// Reference trajectory: fills r for the controller's time t [s]. Must not allocate.
using ReferenceFn = ReferenceFnT<2>;
/// Fingertip reference: fills x_d, dx_d, ddx_d for the controller's time t [s]. Must not allocate.
using TipReferenceFn = ReferenceFnT<2, TipReference>;
/// Gripper reference (x_L, x_E and their derivatives) for the controller's time t [s]. Must not allocate.
using GripperReferenceFn = ReferenceFnT<4, GripperReference>;
/// A hand's bending-angle reference, K n stacked (finger-major). Must not allocate.
using HandReferenceFn = ReferenceFnT<Dynamic>;

/// The loop's measurement: room for every segment of the board; a run of N segments reads
/// the first N entries of q and p.
using LoopMeasurement = MeasurementT<RigLoopConfig::kMaxSegments>;

/// The loop's view of one ControlPeriodT with its supervisor, whatever its controller's
/// segment count and reference space (rig_loop.cpp: LoopPeriodT<N, Reference>).
class LoopPeriod {
 public:
  virtual ~LoopPeriod() = default;
  virtual int segments() const = 0;
  virtual void start(const LoopMeasurement& m) = 0;
  virtual bool step(bool fresh, const LoopMeasurement& m, double t, double dt_controller, double dt_command) = 0;
  /// The command of segment i [bar], after the supervisor.
  virtual double command(int i) const = 0;
  virtual ControllerFault fault() const = 0;
  virtual const SignalSet& signals() const = 0;
  /// The supervisor's judgement of the first segments() readings of m.
  virtual bool readingOk(const LoopMeasurement& m, char* why, std::size_t cap) const = 0;
  virtual long clampedCount() const = 0;
  /// The reference of the last fresh period into the log row (q_d, x_d or the gripper's).
  virtual void logReference(LogRow& row) const = 0;
};

/// Why a run ended early. Sensor: a reading, or the controller refusing its measurement or
/// dt; Reference: the controller refusing a non-finite reference (ControllerFault).
/// TipStale: the newest valid tip older than tip_max_age_s with tip_on_stale = Vent.
enum class Fault { None, Transport, Protocol, Version, Watchdog, Sensor, Reference, TipStale };
const char* faultName(Fault f);

struct RunSummary {
  /// The board that answered the handshake, as its HelloAck says: "<target> (protocol vN,
  /// ... channels, R Hz)"; empty if none answered. (A CAN link carries no target name.)
  std::string board;
  std::int64_t periods = 0, overruns = 0;
  std::int64_t periods_skipped = 0;  ///< deadlines dropped after overruns (wall time kept)
  std::int64_t jitter_median_ns = 0, jitter_p99_ns = 0, jitter_max_ns = 0;
  std::int64_t exec_max_ns = 0;
  std::uint64_t frames_ok = 0;  ///< admitted sensor frames
  std::uint64_t frames_lost = 0, frames_rejected = 0, version_mismatches = 0;
  AdmissionCounts admission;        ///< every board message's verdict (frame_admission.hpp)
  std::uint64_t controller_dt_refused = 0;  ///< admitted frames not stepped on: dt > watchdog
  std::uint64_t stale_periods = 0;  ///< periods without a new sensor frame (measurement held)
  std::uint64_t tx_dropped = 0, log_rows = 0, log_dropped = 0;
  long commands_clamped = 0;
  Fault fault = Fault::None;
  std::string fault_message;
  bool vent_sent = false, vent_confirmed = false;
  double vent_after_fault_ms = -1;  ///< fault detected -> Vent written
  bool tip_source = false;          ///< a tip source was configured (the tip_ counts mean something)
  io::TipReceiverCounts tip;        ///< tip datagrams: received, accepted, dropped by reason
  std::uint64_t tip_stale_periods = 0;  ///< periods with the newest valid tip older than the limit
  double tip_age_max_ms = 0;        ///< largest age of the newest valid tip seen by the controller
  std::string report() const;       ///< the human-readable end-of-run summary
};

class RigLoop {
 public:
  /// `clock`: the host clock (nullptr: CLOCK_MONOTONIC); it must outlive the loop.
  RigLoop(io::Transport& link, const RigLoopConfig& cfg, LogWriter& log, LoopClock* clock = nullptr);

  /// Handshake, then runs until `options.duration_s` (<= 0: forever) or until `*options.stop`
  /// becomes true, then vents. Every path out of run() - normal, stop, fault or exception -
  /// vents first. One entry for every controller the loop serves (explicitly instantiated in
  /// rig_loop.cpp): a finger's bending angles or fingertip, a hand's K fingers, the gripper.
  /// All segments of the run (cfg.segment[0 .. K n - 1], finger-major) are under one
  /// supervisor, so a fault on any finger vents the board.
  /// A gripper run takes over a grasp in hand: its commands start from the measured chamber
  /// pressures (clamped to [0, p_max]) and move from there at the slope limit, not from 0 bar.
  /// @throw io::VersionMismatch (refused to start), io::ProtocolError, io::TransportError,
  ///        io::WatchdogTimeout, io::SensorFault, rt::ReferenceFault, rt::TipStale (tip
  ///        watchdog, on_stale = vent). summary() is valid afterwards either way.
  ///        std::invalid_argument, before anything is sent, for: a K the controller does not
  ///        declare, K n beyond kMaxSegments; a segment's calibration invalid or two segments
  ///        sharing a flex, pressure or valve channel; a log not opened for the controller's
  ///        space, layout (K x n) and signals (LogWriter(path, layout) with
  ///        controller.signals().names()); a controller reading a signal the rig does not
  ///        provide (the tips, without setTipSource); a tip source serving other than K fingers.
  template <int N, class Reference>
  void run(ControllerForT<N, Reference>& controller,
           const typename NotDeduced<ReferenceFnT<N, Reference>>::type& reference, const RunOptions& options);
  /// The same for the controller's own fingers (options {0, duration_s, &stop}).
  template <int N, class Reference>
  void run(ControllerForT<N, Reference>& controller,
           const typename NotDeduced<ReferenceFnT<N, Reference>>::type& reference, double duration_s,
           const std::atomic<bool>& stop) {
    run(controller, reference, RunOptions{0, duration_s, &stop});
  }
  /// The tip stream the loop drains each period (nullptr: none); it must outlive the run. Its
  /// slot f is the run's finger f (0-based), so it serves as many fingers as the run has; a
  /// gripper's or a hand's tips are in the hand frame (the tracker's calibration plane).
  /// Tip capture times are CLOCK_MONOTONIC microseconds of the tracker's host, read against
  /// this loop's clock: the tracker and the rig share a host (or synchronised clocks).
  void setTipSource(io::TipSource* tips) { tips_ = tips; }
  /// What the rig's measurement carries: angles, pressures, and the tip with a tip source.
  unsigned provides() const;

  const RunSummary& summary() const { return summary_; }
  /// Sends Vent + zero valve command (three times: one corrupt frame must not keep a chamber
  /// pressurised) and waits up to 100 ms for the board to report kValvesVented.
  void vent();

 private:
  bool handshake(const std::atomic<bool>& stop);  ///< false if stopped first
  void checkBoardChannels(const io::HelloAck& ack) const;  ///< throws io::ProtocolError
  static std::string describeBoard(const io::HelloAck& ack);  ///< RunSummary::board
  /// The checks every run makes before anything is sent (the list at run()).
  void checkRun(const std::string& controller, unsigned reads, int signals, record::Space space, int fingers,
                int segments) const;
  void runPeriods(LoopPeriod& period, int fingers, double duration_s, const std::atomic<bool>& stop);
  void loop(double duration_s, const std::atomic<bool>& stop);
  // The steps of one period; each returns false when it set a fault (the run ends).
  bool readBoard(std::int64_t wake, bool& fresh);
  bool judgeReading(std::int64_t now);
  bool frameTiming(std::int64_t wake, double& dt);
  bool commandPeriod(bool step, double dt, std::int64_t wake);
  bool readTip(std::int64_t wake, bool& tip_ok);
  void takeTips(std::int64_t wake);
  void logPeriod(std::int64_t wake, std::int64_t done);
  void nextDeadline(std::int64_t done);
  bool setFault(Fault f, std::int64_t t, const char* fmt, ...);
  void finishSummary();

  io::Transport& link_;
  RigLoopConfig cfg_;
  LogWriter& log_;
  MonotonicLoopClock monotonic_;
  LoopClock* clock_;
  TimingStats timing_;
  RunSummary summary_;
  std::uint16_t tx_seq_ = 0;
  std::int64_t fault_ns_ = 0;
  bool handshake_done_ = false;
  std::uint16_t board_rate_hz_ = 0;  ///< from the HelloAck (0: not said)
  std::uint8_t board_valves_ = 0;    ///< valve channels the board serves (HelloAck): every command carries them all
  std::uint16_t hello_ack_seq_ = 0;  ///< the board's sequence starts there
  int segments_ = 2;                  ///< segments of the running controller (K n)
  int fingers_ = 1;                   ///< fingers of the running controller (K)

  // State of the running loop, shared by the period's steps.
  std::int64_t period_ns_ = 0, deadline_ = 0, t_start_ = 0, last_frame_ns_ = 0, last_command_ns_ = 0;
  Watchdog watchdog_;
  FrameAdmission admission_;
  io::Message msg_;
  io::SensorFrame frame_{};          ///< newest admitted sensor frame
  std::uint16_t frame_seq_ = 0;
  bool have_frame_ = false, controller_started_ = false;
  std::uint32_t board_t0_us_ = 0, stepped_board_us_ = 0;
  LoopMeasurement m_;
  LoopPeriod* period_ = nullptr;  ///< the controller, reference and supervisor of the run
  io::TipSource* tips_ = nullptr;
  std::array<bool, kMaxFingers> tip_taken_{};  ///< per finger: the newest frame is in m_.tips (time mapped once)
  LogRow row_;
  char why_[256] = {};
};

}  // namespace softgrip::rt
