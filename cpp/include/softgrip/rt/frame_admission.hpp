// Which of the board's messages the rig loop may act on. The board cannot be trusted to
// number and stamp its messages correctly (a replayed or reordered frame, a duplicate, a
// board whose clock resets or freezes), and nothing it sends may steer the host's notion of
// time: the loop's watchdog, rate limit and controller only ever see messages admitted here.
//
// Sequence: every board message (SensorFrame, Heartbeat, Error, ...) carries the board's one
// counter, +1 per message (docs/protocol.md). A message is *in sequence* when its seq is
// ahead of the newest admitted one by 1..32767 (mod 2^16); the skipped numbers are counted
// as lost. A seq equal to the newest is a duplicate; one behind it is late: a reordered
// message if its number was counted lost in the last 64 (the loss is taken back), otherwise
// a replay. Late messages and duplicates are never admitted.
//
// Board time (SensorFrames only): an admitted frame's board_time_us must be ahead of the
// newest admitted frame's by at least `min_advance_us` (the loop: half a board sample
// period; a clock that stands still or steps back is refused) and at most `max_advance_us`
// (the watchdog: a board clock that claims more time passed than the host would have
// tolerated jumped). The difference is taken signed, so a step back is never read as the
// ~71 min of an unsigned wrap. A refused frame does not
// move the reference, so one bad stamp costs one frame, not the rest of the run.
//
// A frame with the ADC-overrun status bit is in sequence but has no trustworthy sampling
// instant: it is counted and not admitted (it does not feed the watchdog).
//
// Pure and allocation-free: the loop calls it for every message it reads.
#pragma once

#include <cstdint>

namespace softgrip::rt {

enum class Admission {
  Admitted,       ///< in sequence, on time: the loop may use it
  Duplicate,      ///< the same seq as the newest admitted message
  Reordered,      ///< late, its seq had been counted lost (the loss is taken back)
  Replayed,       ///< late (or far ahead), never counted lost: an old message again
  TimeNotAdvancing,  ///< board time advanced less than the bound (stood still, stepped back)
  TimeJump,       ///< board time ahead by more than the bound
  AdcOverrun,     ///< in sequence, but flagged: the board missed an ADC conversion
};
const char* toString(Admission a);

struct AdmissionCounts {
  std::uint64_t admitted = 0, lost = 0, duplicates = 0, reordered = 0, replayed = 0;
  std::uint64_t time_not_advancing = 0, time_jumps = 0, adc_overruns = 0;
  /// Messages refused for their seq or time (not ADC overruns): what the loop limits.
  std::uint64_t outOfSequence() const {
    return duplicates + reordered + replayed + time_not_advancing + time_jumps;
  }
};

class FrameAdmission {
 public:
  FrameAdmission(std::uint32_t min_advance_us, std::uint32_t max_advance_us)
      : min_advance_us_(min_advance_us), max_advance_us_(max_advance_us) {}

  /// Judges a board message that is not a SensorFrame (sequence only).
  Admission message(std::uint16_t seq);
  /// Judges a SensorFrame: sequence, then board time, then the ADC-overrun bit.
  Admission sensorFrame(std::uint16_t seq, std::uint32_t board_time_us, bool adc_overrun);

  const AdmissionCounts& counts() const { return n_; }
  std::uint16_t lastSeq() const { return last_seq_; }
  std::uint32_t lastBoardTimeUs() const { return last_time_us_; }

 private:
  /// Sequence verdict; on Admitted the seq state has moved on.
  Admission sequence(std::uint16_t seq);
  Admission count(Admission a);

  std::uint32_t min_advance_us_, max_advance_us_;
  bool seq_known_ = false, time_known_ = false;
  std::uint16_t last_seq_ = 0;
  std::uint32_t last_time_us_ = 0;
  /// Bit i set: seq (last_seq_ - 1 - i) was skipped and counted lost.
  std::uint64_t missing_ = 0;
  AdmissionCounts n_;
};

}  // namespace softgrip::rt
