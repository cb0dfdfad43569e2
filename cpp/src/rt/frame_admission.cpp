#include "softgrip/rt/frame_admission.hpp"

namespace softgrip::rt {

const char* toString(Admission a) {
  switch (a) {
    case Admission::Admitted: return "admitted";
    case Admission::Duplicate: return "duplicate";
    case Admission::Reordered: return "reordered";
    case Admission::Replayed: return "replayed";
    case Admission::TimeNotAdvancing: return "board time not advancing";
    case Admission::TimeJump: return "board time jump";
    case Admission::AdcOverrun: return "ADC overrun";
  }
  return "?";
}

namespace {
std::uint64_t lowBits(unsigned k) { return k >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << k) - 1; }
}  // namespace

Admission FrameAdmission::count(Admission a) {
  switch (a) {
    case Admission::Admitted: ++n_.admitted; break;
    case Admission::Duplicate: ++n_.duplicates; break;
    case Admission::Reordered: ++n_.reordered; break;
    case Admission::Replayed: ++n_.replayed; break;
    case Admission::TimeNotAdvancing: ++n_.time_not_advancing; break;
    case Admission::TimeJump: ++n_.time_jumps; break;
    case Admission::AdcOverrun: ++n_.adc_overruns; break;
  }
  return a;
}

Admission FrameAdmission::sequence(std::uint16_t seq) {
  if (!seq_known_) {
    seq_known_ = true;
    last_seq_ = seq;
    return Admission::Admitted;
  }
  const std::uint16_t ahead = static_cast<std::uint16_t>(seq - last_seq_);
  if (ahead == 0) return Admission::Duplicate;
  if (ahead < 0x8000) {
    const unsigned skipped = ahead - 1u;
    n_.lost += skipped;
    missing_ = (ahead >= 64 ? 0 : missing_ << ahead) | lowBits(skipped);
    last_seq_ = seq;
    return Admission::Admitted;
  }
  const unsigned behind = static_cast<std::uint16_t>(last_seq_ - seq);  // 1..32768
  if (behind <= 64 && (missing_ >> (behind - 1) & 1u)) {
    missing_ &= ~(std::uint64_t{1} << (behind - 1));
    --n_.lost;  // it was late, not lost
    return Admission::Reordered;
  }
  return Admission::Replayed;
}

Admission FrameAdmission::message(std::uint16_t seq) { return count(sequence(seq)); }

Admission FrameAdmission::sensorFrame(std::uint16_t seq, std::uint32_t board_time_us, bool adc_overrun) {
  const Admission s = sequence(seq);
  if (s != Admission::Admitted) return count(s);
  if (time_known_) {
    // signed difference: a clock that stepped back shows as <= 0, not as ~71 min ahead
    const std::int64_t advance = static_cast<std::int32_t>(board_time_us - last_time_us_);
    if (advance <= 0 || advance < static_cast<std::int64_t>(min_advance_us_)) return count(Admission::TimeNotAdvancing);
    if (advance > static_cast<std::int64_t>(max_advance_us_)) return count(Admission::TimeJump);
  }
  if (adc_overrun) return count(Admission::AdcOverrun);
  time_known_ = true;
  last_time_us_ = board_time_us;
  return count(Admission::Admitted);
}

}  // namespace softgrip::rt
