// FrameAdmission against a second, set-based formulation of the same rules: over random
// streams with drops, reorders, duplicates and replays, every verdict and the loss count
// must agree with the oracle's.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <set>
#include <vector>

#include "softgrip/rt/frame_admission.hpp"

using softgrip::rt::Admission;
using softgrip::rt::FrameAdmission;

namespace {

// The rules written with sets of unwrapped sequence numbers (no bit window, no modular
// arithmetic beyond the unwrapping the generator itself knows).
struct Oracle {
  long newest = -1;
  std::set<long> seen, missing;
  long lost = 0;
  Admission judge(long s) {
    if (newest < 0) {
      newest = s;
      seen.insert(s);
      return Admission::Admitted;
    }
    if (s == newest) return Admission::Duplicate;
    if (s > newest) {
      for (long k = newest + 1; k < s; ++k) {
        missing.insert(k);
        ++lost;
      }
      newest = s;
      seen.insert(s);
      return Admission::Admitted;
    }
    if (newest - s <= 64 && missing.count(s)) {
      missing.erase(s);
      seen.insert(s);
      --lost;
      return Admission::Reordered;
    }
    return Admission::Replayed;
  }
};

}  // namespace

TEST(FrameAdmission, AgreesWithASetBasedOracleOnRandomStreams) {
  std::mt19937 rng(12345);
  for (int stream = 0; stream < 200; ++stream) {
    FrameAdmission a(0, 1u << 30);
    Oracle o;
    const long start = std::uniform_int_distribution<long>(0, 65535)(rng);  // wraps inside
    std::vector<long> out;                                                   // what the board "sends"
    for (long s = start; s < start + 3000; ++s) {
      const int r = std::uniform_int_distribution<int>(0, 99)(rng);
      if (r < 5) continue;                             // lost on the link
      if (r < 10 && !out.empty()) {                    // reordered: send before the previous one
        out.insert(out.end() - 1, s);
        continue;
      }
      out.push_back(s);
      if (r < 13) out.push_back(s);                    // duplicated
      if (r < 15 && s - start > 100) out.push_back(s - std::uniform_int_distribution<long>(1, 100)(rng));  // replay
    }
    for (long s : out) {
      const Admission expect = o.judge(s);
      const Admission got = a.message(static_cast<std::uint16_t>(s & 0xFFFF));
      ASSERT_EQ(got, expect) << "stream " << stream << " seq " << s;
    }
    EXPECT_EQ(a.counts().lost, static_cast<std::uint64_t>(o.lost));
  }
}

TEST(FrameAdmission, BoardTimeMustAdvanceWithinItsBounds) {
  FrameAdmission a(500, 20000);  // [0.5 ms, 20 ms]
  EXPECT_EQ(a.sensorFrame(1, 1000, false), Admission::Admitted);
  EXPECT_EQ(a.sensorFrame(2, 2000, false), Admission::Admitted);
  EXPECT_EQ(a.sensorFrame(3, 2000, false), Admission::TimeNotAdvancing);  // frozen clock
  EXPECT_EQ(a.sensorFrame(4, 1500, false), Admission::TimeNotAdvancing);  // stepped back
  EXPECT_EQ(a.sensorFrame(5, 2400, false), Admission::TimeNotAdvancing);  // 0.4 ms: too close
  EXPECT_EQ(a.sensorFrame(6, 22001, false), Admission::TimeJump);          // 20.001 ms
  EXPECT_EQ(a.sensorFrame(7, 22000, false), Admission::Admitted);          // exactly 20 ms
  EXPECT_EQ(a.lastBoardTimeUs(), 22000u);
  EXPECT_EQ(a.counts().time_not_advancing, 3u);
  EXPECT_EQ(a.counts().time_jumps, 1u);
  EXPECT_EQ(a.counts().lost, 0u);  // the refused frames were in sequence: not lost
}

TEST(FrameAdmission, BoardTimeIsComparedSignedAcrossTheWrap) {
  // 2^32 us wrap after 71.6 min: ahead across the wrap is ahead, a step back is not ~71 min ahead
  FrameAdmission a(500, 20000);
  EXPECT_EQ(a.sensorFrame(1, 0xFFFFFC18u, false), Admission::Admitted);  // 2^32 - 1000
  EXPECT_EQ(a.sensorFrame(2, 0u, false), Admission::Admitted);           // +1 ms across the wrap
  EXPECT_EQ(a.sensorFrame(3, 0xFFFFFFF0u, false), Admission::TimeNotAdvancing);
}

TEST(FrameAdmission, AdcOverrunIsInSequenceButNotAdmitted) {
  FrameAdmission a(500, 20000);
  EXPECT_EQ(a.sensorFrame(1, 1000, false), Admission::Admitted);
  EXPECT_EQ(a.sensorFrame(2, 2000, true), Admission::AdcOverrun);
  EXPECT_EQ(a.sensorFrame(3, 3000, false), Admission::Admitted);
  EXPECT_EQ(a.counts().lost, 0u);
  EXPECT_EQ(a.counts().adc_overruns, 1u);
  EXPECT_EQ(a.counts().outOfSequence(), 0u);
}
