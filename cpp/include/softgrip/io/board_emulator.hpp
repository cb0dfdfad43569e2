// The board's side of the protocol, for softgrip-virtual-rig and the loop tests: answers
// the handshake, streams sensor frames at a fixed rate on absolute deadlines, applies valve
// commands to a plant, vents on Vent or when commands stop (the board's own watchdog, which
// also covers a host that died without venting), and injects faults on request.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <random>

#include "softgrip/io/calibration.hpp"
#include "softgrip/io/frame_codec.hpp"
#include "softgrip/io/serial_transport.hpp"

namespace softgrip::io {

/// What stands behind the board: chamber pressures and bending angles of one finger (two
/// segments) or of a hand (finger-major: finger 1 segment 1..n, finger 2 segment 1..n, ...).
/// The arrays hold segments() values, segment i on BoardConfig::segment[i]'s channels.
class BoardPlant {
 public:
  virtual ~BoardPlant() = default;
  /// Segments behind the board (at most BoardConfig::channels).
  virtual int segments() const { return 2; }
  /// Valve set-points [bar] (0 after a vent), segments() of them.
  virtual void setCommand(const double p_cmd[2]) = 0;
  /// Advances one sample period dt [s].
  virtual void advance(double dt) = 0;
  /// Current readings: q [rad], p [bar], segments() of each; NaN allowed (a failed sensor).
  virtual void read(double q[2], double p[2]) const = 0;
  /// Opens every chamber to atmosphere.
  virtual void vent() = 0;
};

struct FaultInjection {
  double stop_after_s = -1;        ///< stop streaming this long after streaming started
  double corrupt_fraction = 0;     ///< fraction of frames with one byte changed
  double drop_fraction = 0;        ///< fraction of frames never sent
  double pause_at_s = -1;          ///< pause streaming at this time ...
  double pause_ms = 0;             ///< ... for this long, then resume
  double nan_at_s = -1;            ///< from then on a flex reading is NaN (flagged invalid) ...
  int nan_channel = -1;            ///< ... that of this board flex channel (-1: segment 1's)
  double out_of_range_at_s = -1;   ///< from then on the flex counts read full scale (broken wire)
  int version = kProtocolVersion;  ///< protocol version the board claims (1: a v1 board, refused by the host)
  std::uint32_t seed = 1;
  // Faults of sequence and time: what a broken or hostile board can send that only the
  // host's semantic checks catch (every one of them a CRC-valid frame).
  double clock_step_at_s = -1;     ///< from then on board_time_us is off by ...
  double clock_step_ms = 0;        ///< ... this much (negative: the clock stepped back)
  double replay_at_s = -1;         ///< re-send `replay_count` frames sent 50 frames earlier
  int replay_count = 1;
  double reorder_at_s = -1;        ///< send the next two frames in swapped order
  double duplicate_at_s = -1;      ///< send one frame `duplicate_count` more times
  int duplicate_count = 1;
  double freeze_at_s = -1;         ///< from then on repeat the last frame, byte for byte
  double foreign_at_s = -1;        ///< send one CRC-valid frame of protocol version kProtocolVersion + 1
  double heartbeat_every_ms = 0;   ///< interleave a Heartbeat this often (shares the seq)
  double error_at_s = -1;          ///< send an Error report (code 0x0101, detail 1)
  double reserved_status_at_s = -1;  ///< from then on set status bit 3 (reserved)
  double adc_overrun_at_s = -1;    ///< set the ADC-overrun bit for ...
  int adc_overrun_frames = 1;      ///< ... this many frames
  double self_vent_at_s = -1;      ///< vent on its own (as if its command watchdog fired)
};

struct BoardConfig {
  double rate_hz = 1000;
  double command_timeout_s = 0.05;  ///< board-side watchdog on valve commands
  int channels = kDefaultChannels;  ///< flex, pressure and valve channels served (HelloAck), 1..kMaxChannels
  SegmentCalibration segment[kMaxChannels];  ///< the plant's segments() first entries are used
  FaultInjection faults;
};


struct BoardEvents {
  std::int64_t streaming_started_ns = 0, streaming_stopped_ns = 0, vent_received_ns = 0;
  std::int64_t first_command_ns = 0, command_timeout_ns = 0, fault_injected_ns = 0;
  std::uint64_t frames_sent = 0, frames_corrupted = 0, frames_dropped = 0, commands = 0;
  /// frames the link would not take whole within its 2 ms (a full pty): not written, or their
  /// tail missing, so the host sees a gap or one invalid frame merged with the next
  std::uint64_t frames_unsent = 0;
};

class BoardEmulator {
 public:
  BoardEmulator(SerialTransport& link, BoardPlant& plant, const BoardConfig& cfg);
  /// Runs until `stop` is set or `max_s` (> 0) has passed. Writes one line per event to
  /// `events` (if non-null): "event <name> t_mono_ns=<CLOCK_MONOTONIC ns>".
  void run(const std::atomic<bool>& stop, double max_s = -1, std::FILE* events = nullptr);
  const BoardEvents& events() const { return ev_; }

 private:
  void loop(const std::atomic<bool>& stop, double max_s, std::FILE* events);
  void checkCommandTimeout(std::int64_t now, std::FILE* events);  ///< the board-side watchdog
  bool silent(double ts, std::int64_t now, std::FILE* events);     ///< stop-after, pause: no frame now
  /// The frame of tick `ticks` (period [ns]) with the injected sensor faults due at ts.
  SensorFrame sample(std::int64_t ticks, std::int64_t period, double ts, std::int64_t now, std::FILE* events);
  void handle(const Message& m, std::int64_t now, std::FILE* events);
  void sendFrame(const SensorFrame& f, double ts, std::FILE* events);
  void sendExtras(double ts, std::FILE* events);  ///< heartbeats, Error, foreign frame, self-vent
  void sendBytes(const std::uint8_t* frame, std::size_t n);
  void remember(const std::uint8_t* frame, std::size_t n);

  SerialTransport& link_;
  BoardPlant& plant_;
  BoardConfig cfg_;
  BoardEvents ev_;
  std::mt19937 rng_;
  std::uint16_t seq_ = 0;
  bool streaming_ = false, vented_ = false;
  std::int64_t last_command_ns_ = 0;
  double p_cmd_[kMaxChannels] = {};
  // the frames sent last, for replays and the frozen board
  static constexpr int kHistory = 64;
  std::uint8_t history_[kHistory][kMaxFrame] = {};
  std::size_t history_len_[kHistory] = {};
  std::uint64_t history_n_ = 0;
  bool replayed_ = false, reordered_ = false, duplicated_ = false, foreign_sent_ = false, error_sent_ = false;
  bool frozen_ = false, self_vented_ = false, clock_stepped_ = false;
  bool stopped_streaming_ = false, paused_ = false, faulted_ = false;  ///< of the current run()
  int adc_overruns_left_ = -1;
  std::uint8_t held_[kMaxFrame] = {};  ///< a frame held back to be sent after the next
  std::size_t held_len_ = 0;
  double next_heartbeat_s_ = 0;
};

}  // namespace softgrip::io
