// CAN mapping: every message survives toCanFrames -> CanAssembler, sensor frames are only
// assembled from three parts of the same sequence byte, and 12-bit limits are enforced.
#include <gtest/gtest.h>

#include "softgrip/io/can_mapping.hpp"

using namespace softgrip::io;

TEST(CanMapping, RoundTripsEveryMessageType) {
  SensorFrame sf;
  sf.board_time_us = 987654321;
  sf.flex = {1, 2, 4095, 2048};
  sf.pressure = {4095, 0, 17, 3000};
  sf.status = kValvesVented | kAdcOverrun;
  ValveCommand vc;
  vc.valve = {0, 4095, 1234, 7};
  const Message msgs[] = {Message{3, Hello{}}, Message{4, HelloAck{}}, Message{5, sf}, Message{6, vc},
                          Message{7, Vent{}}, Message{8, Heartbeat{99, BoardState::Vented, 2}},
                          Message{9, ErrorReport{1, 2}}};
  CanAssembler a;
  for (const Message& m : msgs) {
    CanFrame f[3];
    const int n = toCanFrames(m, f);
    ASSERT_GT(n, 0);
    Message out;
    CanAssembler::Result r = CanAssembler::Result::Incomplete;
    for (int i = 0; i < n; ++i) r = a.feed(f[i], out);
    ASSERT_EQ(r, CanAssembler::Result::Message);
    EXPECT_TRUE(out == m);
  }
  EXPECT_EQ(a.rejected(), 0u);
}

TEST(CanMapping, CountsAbove12BitsAreNotRepresentable) {
  ValveCommand vc;
  vc.valve = {4096, 0, 0, 0};
  CanFrame f[3];
  EXPECT_EQ(toCanFrames(Message{0, vc}, f), 0);
}

TEST(CanMapping, SensorPartsOfDifferentSamplesAreNotJoined) {
  SensorFrame sf;
  CanFrame a[3], b[3];
  toCanFrames(Message{10, sf}, a);
  toCanFrames(Message{11, sf}, b);
  CanAssembler asmb;
  Message out;
  EXPECT_EQ(asmb.feed(a[0], out), CanAssembler::Result::Incomplete);  // flex of 10
  EXPECT_EQ(asmb.feed(b[1], out), CanAssembler::Result::Incomplete);  // pressure of 11: drops 10
  EXPECT_EQ(asmb.feed(b[2], out), CanAssembler::Result::Rejected);    // time of 11 without flex
  EXPECT_EQ(asmb.rejected(), 2u);
  for (int i = 0; i < 3; ++i) asmb.feed(b[i], out);
  EXPECT_EQ(out.seq, 11);
}

TEST(CanMapping, SequenceByteIsUnwrappedTo16Bits) {
  CanAssembler a;
  Message out;
  CanFrame f[3];
  for (int s = 250; s < 520; ++s) {
    toCanFrames(Message{static_cast<std::uint16_t>(s), Vent{}}, f);
    ASSERT_EQ(a.feed(f[0], out), CanAssembler::Result::Message);
    ASSERT_EQ(out.seq, s);
  }
}
