// CAN mapping: every message survives toCanFrames -> CanAssembler for every channel count,
// sensor samples are only assembled from every part of one sequence byte, valve commands from
// their groups in order, and 12-bit limits are enforced. (That the frames match
// docs/softgrip.dbc is tests/python/test_dbc.py, with cantools.)
#include <gtest/gtest.h>

#include <random>

#include "softgrip/io/can_mapping.hpp"

using namespace softgrip::io;

namespace {
SensorFrame sensorFrame(int channels, std::mt19937& rng) {
  SensorFrame sf;
  sf.channels = static_cast<std::uint8_t>(channels);
  sf.board_time_us = static_cast<std::uint32_t>(rng());
  for (int i = 0; i < channels; ++i) {
    sf.flex[i] = static_cast<std::uint16_t>(rng() % 4096);
    sf.pressure[i] = static_cast<std::uint16_t>(rng() % 4096);
  }
  sf.status = kValvesVented | kAdcOverrun;
  return sf;
}
ValveCommand valveCommand(int channels, std::mt19937& rng) {
  ValveCommand vc;
  vc.channels = static_cast<std::uint8_t>(channels);
  for (int i = 0; i < channels; ++i) vc.valve[i] = static_cast<std::uint16_t>(rng() % 4096);
  return vc;
}
}  // namespace

TEST(CanMapping, RoundTripsEveryMessageTypeForEveryChannelCount) {
  std::mt19937 rng(3);
  CanAssembler a;
  std::uint16_t seq = 0;
  for (int channels = 1; channels <= kMaxChannels; ++channels) {
    HelloAck ack;
    ack.n_flex = ack.n_pressure = ack.n_valves = static_cast<std::uint8_t>(channels);
    const Message msgs[] = {Message{seq++, Hello{}}, Message{seq++, ack},
                            Message{seq++, sensorFrame(channels, rng)}, Message{seq++, valveCommand(channels, rng)},
                            Message{seq++, Vent{}}, Message{seq++, Heartbeat{99, BoardState::Vented, 2}},
                            Message{seq++, ErrorReport{1, 2}}};
    for (const Message& m : msgs) {
      CanFrame f[kMaxCanFrames];
      const int n = toCanFrames(m, f);
      ASSERT_GT(n, 0);
      Message out;
      CanAssembler::Result r = CanAssembler::Result::Incomplete;
      for (int i = 0; i < n; ++i) {
        r = a.feed(f[i], out);
        if (i + 1 < n) ASSERT_EQ(r, CanAssembler::Result::Incomplete);
      }
      ASSERT_EQ(r, CanAssembler::Result::Message);
      EXPECT_TRUE(out == m) << channels << " channels, " << typeName(static_cast<std::uint8_t>(typeOf(m.payload)));
    }
  }
  EXPECT_EQ(a.rejected(), 0u);
}

TEST(CanMapping, FramesPerMessageGrowWithTheChannelGroups) {
  std::mt19937 rng(4);
  CanFrame f[kMaxCanFrames];
  for (int channels = 1; channels <= kMaxChannels; ++channels) {
    const int groups = (channels + 3) / 4;
    EXPECT_EQ(toCanFrames(Message{0, sensorFrame(channels, rng)}, f), 2 * groups + 1);
    EXPECT_EQ(f[2 * groups].id, kCanSensorTime);
    EXPECT_EQ(toCanFrames(Message{0, valveCommand(channels, rng)}, f), groups);
  }
}

TEST(CanMapping, CountsAbove12BitsAndBadChannelCountsAreNotRepresentable) {
  ValveCommand vc;
  vc.valve = {4096, 0, 0, 0};
  CanFrame f[kMaxCanFrames];
  EXPECT_EQ(toCanFrames(Message{0, vc}, f), 0);
  SensorFrame sf;
  sf.channels = 16;
  sf.pressure[15] = 4096;
  EXPECT_EQ(toCanFrames(Message{0, sf}, f), 0);
  sf.channels = 17;
  sf.pressure[15] = 0;
  EXPECT_EQ(toCanFrames(Message{0, sf}, f), 0);
}

TEST(CanMapping, SensorPartsOfDifferentSamplesAreNotJoined) {
  SensorFrame sf;
  CanFrame a[kMaxCanFrames], b[kMaxCanFrames];
  ASSERT_EQ(toCanFrames(Message{10, sf}, a), 3);  // 4 channels: flex, pressure, time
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

TEST(CanMapping, ASampleMissingAGroupOrWithAnExtraOneIsRejected) {
  std::mt19937 rng(5);
  CanFrame f[kMaxCanFrames];
  const int n = toCanFrames(Message{20, sensorFrame(9, rng)}, f);  // groups 0..2: 3 + 3 + 1 frames
  ASSERT_EQ(n, 7);
  for (int skip = 0; skip < n - 1; ++skip) {
    CanAssembler a;
    Message out;
    CanAssembler::Result r = CanAssembler::Result::Incomplete;
    for (int i = 0; i < n; ++i)
      if (i != skip) r = a.feed(f[i], out);
    EXPECT_EQ(r, CanAssembler::Result::Rejected) << "part " << skip << " missing";
  }
  // a group beyond the channel count (a board that sends groups 0..3 but says 9 channels:
  // groups 0..2), its counts 0 so that only the group check can refuse it
  SensorFrame sixteen = sensorFrame(16, rng);
  for (int ch = 9; ch < 16; ++ch) sixteen.flex[ch] = sixteen.pressure[ch] = 0;
  CanFrame g[kMaxCanFrames];
  ASSERT_EQ(toCanFrames(Message{20, sixteen}, g), 9);
  CanAssembler a;
  Message out;
  for (int i = 0; i < 8; ++i) a.feed(g[i], out);
  EXPECT_EQ(a.feed(f[6], out), CanAssembler::Result::Rejected);
}

TEST(CanMapping, CountsBeyondTheChannelCountMustBeZero) {
  std::mt19937 rng(6);
  CanFrame f[kMaxCanFrames];
  ASSERT_EQ(toCanFrames(Message{1, valveCommand(3, rng)}, f), 1);
  f[0].data[7] = 0x10;  // valve_3's high bits: a channel the command does not carry
  CanAssembler a;
  Message out;
  EXPECT_EQ(a.feed(f[0], out), CanAssembler::Result::Rejected);
}

TEST(CanMapping, ValveGroupsMustArriveInOrderWithOneSeqAndCount) {
  std::mt19937 rng(7);
  CanFrame f[kMaxCanFrames], g[kMaxCanFrames];
  ASSERT_EQ(toCanFrames(Message{30, valveCommand(16, rng)}, f), 4);
  toCanFrames(Message{31, valveCommand(16, rng)}, g);
  CanAssembler a;
  Message out;
  EXPECT_EQ(a.feed(f[0], out), CanAssembler::Result::Incomplete);
  EXPECT_EQ(a.feed(f[2], out), CanAssembler::Result::Rejected);  // group 1 lost
  EXPECT_EQ(a.feed(f[0], out), CanAssembler::Result::Incomplete);
  EXPECT_EQ(a.feed(g[1], out), CanAssembler::Result::Rejected);  // group 1 of another command
  for (int i = 0; i < 4; ++i) a.feed(g[i], out);
  EXPECT_EQ(out.seq, 31);
}

TEST(CanMapping, SequenceByteIsUnwrappedTo16Bits) {
  CanAssembler a;
  Message out;
  CanFrame f[kMaxCanFrames];
  for (int s = 250; s < 520; ++s) {
    toCanFrames(Message{static_cast<std::uint16_t>(s), Vent{}}, f);
    ASSERT_EQ(a.feed(f[0], out), CanAssembler::Result::Message);
    ASSERT_EQ(out.seq, s);
  }
}

TEST(CanTable, IdsAreUniqueAndSignalsFitTheirFrames) {
  const auto& t = canTable();
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_LE(t[i].signals.size(), static_cast<std::size_t>(kMaxCanSignals)) << t[i].name;
    EXPECT_EQ(t[i].signals[0].name, "seq");
    std::uint64_t used = 0;
    for (const CanSignal& s : t[i].signals) {
      EXPECT_LE(s.start + s.bits, 8 * t[i].dlc) << t[i].name << "." << s.name;
      const std::uint64_t mask = s.max() << s.start;
      EXPECT_EQ(used & mask, 0u) << t[i].name << "." << s.name << " overlaps";
      used |= mask;
    }
    for (std::size_t j = i + 1; j < t.size(); ++j) EXPECT_NE(t[i].id, t[j].id);
  }
  EXPECT_EQ(canTable().front().id, kCanVent);  // lowest id: wins arbitration
}
