// The board's protocol logic (firmware/core/sg_board.c) run on the host behind a recording
// hardware layer, and spoken to as softgrip-rig speaks to it: frames made by the host's
// encoder, the board's output read back by the host's stream decoder. Judged on the board's
// ticks (the only clock it has): handshake, streaming schedule, command watchdog, over-pressure
// vent, version refusal, hostile input.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "sg_board.h"
#include "sg_hal.h"
#include "softgrip/io/frame_codec.hpp"

using namespace softgrip::io;

namespace {
// The recording hardware layer: what the board wrote, and the readings it will sample.
struct FakeHal {
  std::vector<std::uint8_t> tx;
  std::vector<std::string> console;
  std::uint16_t valve[SG_MAX_CHANNELS] = {};
  std::uint16_t pressure[SG_MAX_CHANNELS] = {};
  int vents = 0;
};
FakeHal hal;
}  // namespace

extern "C" {
void sg_hal_init(uint32_t) {}
uint32_t sg_hal_ticks(void) { return 0; }
void sg_hal_adc_sample(uint16_t* flex, uint16_t* pressure, int n) {
  for (int i = 0; i < n; ++i) flex[i] = static_cast<std::uint16_t>(1000 + i), pressure[i] = hal.pressure[i];
}
void sg_hal_valve_set(int ch, uint16_t counts) { hal.valve[ch] = counts; }
void sg_hal_vent(void) {
  ++hal.vents;
  for (auto& v : hal.valve) v = 0;
}
int sg_hal_uart_read(uint8_t*) { return 0; }
void sg_hal_uart_write(const uint8_t* data, size_t n) { hal.tx.insert(hal.tx.end(), data, data + n); }
void sg_hal_console(const char* text) { hal.console.emplace_back(text); }
void sg_hal_idle(uint32_t) {}
const char* sg_hal_target(void) { return "host-test"; }
}

namespace {
constexpr std::uint32_t kTimeout = 50;
constexpr std::uint16_t kMaxPressure = 3400;

class BoardLogic : public ::testing::Test {
 protected:
  void SetUp() override {
    hal = FakeHal{};
    for (auto& p : hal.pressure) p = 400;
    const sg_board_config cfg{6, 1000, kTimeout, kMaxPressure};
    sg_board_init(&board, &cfg);
  }
  void send(const Message& m, std::uint32_t tick, std::uint8_t version = kProtocolVersion) {
    std::uint8_t frame[kMaxFrame];
    const std::size_t n = encodeFrame(m, frame, version);
    sendBytes(std::vector<std::uint8_t>(frame, frame + n), tick);
  }
  void sendBytes(const std::vector<std::uint8_t>& bytes, std::uint32_t tick) {
    for (std::uint8_t b : bytes) sg_board_on_byte(&board, b, tick);
  }
  void command(std::uint32_t tick, std::uint16_t counts = 1365, int channels = 6) {
    ValveCommand c;
    c.channels = static_cast<std::uint8_t>(channels);
    for (int i = 0; i < channels; ++i) c.valve[i] = counts;
    send(Message{tx_seq++, c}, tick);
  }
  // Everything the board sent since the last call, decoded by the host's decoder.
  std::vector<Message> received() {
    std::vector<Message> out;
    Message m;
    for (std::uint8_t b : hal.tx) {
      const auto r = host.feed(b, m);
      EXPECT_NE(r, FrameDecoder::Result::Rejected) << "the board sent a malformed frame";
      if (r == FrameDecoder::Result::Message) out.push_back(m);
    }
    hal.tx.clear();
    return out;
  }
  std::vector<SensorFrame> framesFor(std::uint32_t from, std::uint32_t to) {  // ticks (from, to]
    for (std::uint32_t t = from + 1; t <= to; ++t) sg_board_on_ticks(&board, t);
    std::vector<SensorFrame> out;
    for (const Message& m : received())
      if (const auto* f = std::get_if<SensorFrame>(&m.payload)) out.push_back(*f);
    return out;
  }
  sg_board board{};
  FrameDecoder host;
  std::uint16_t tx_seq = 0;
};

TEST_F(BoardLogic, AnswersHelloWithItsVersionChannelsAndRateThenStreamsOneFramePerTick) {
  sg_board_on_ticks(&board, 7);  // idle: no frames before the handshake
  EXPECT_TRUE(received().empty());
  send(Message{tx_seq++, Hello{}}, 7);
  const auto ack = received();
  ASSERT_EQ(ack.size(), 1u);
  const auto& a = std::get<HelloAck>(ack[0].payload);
  EXPECT_EQ(a.version, kProtocolVersion);
  EXPECT_EQ(a.n_flex, 6);
  EXPECT_EQ(a.n_valves, 6);
  EXPECT_EQ(a.sample_rate_hz, 1000);
  EXPECT_EQ(a.targetName(), "host-test");  // sg_hal_target() of this file's HAL
  EXPECT_NE(hal.console.back().find("sgfw hello target=host-test protocol=3 tick=7 channels=6"), std::string::npos);
  EXPECT_NE(hal.console.back().find(" ack_seq=" + std::to_string(ack[0].seq) + "\n"), std::string::npos);
  for (std::uint32_t t = 8; t <= 20; ++t) command(t);
  // frames follow the ticks exactly: one per tick, stamped with the tick's sampling instant
  std::uint32_t t = 7;
  for (const SensorFrame& f : framesFor(7, 20)) {
    ++t;
    EXPECT_EQ(f.board_time_us, t * 1000u);
    EXPECT_EQ(f.channels, 6);
    EXPECT_EQ(f.status, 0);
    EXPECT_EQ(f.flex[5], 1005);
  }
  EXPECT_EQ(t, 20u);
  EXPECT_EQ(hal.valve[3], 1365);
}

TEST_F(BoardLogic, OneSequenceCounterOverEveryMessageTheBoardSends) {
  send(Message{tx_seq++, Hello{}}, 0);
  command(1);
  for (std::uint32_t t = 1; t <= 3; ++t) sg_board_on_ticks(&board, t);
  hal.pressure[2] = kMaxPressure + 1;  // an Error among the frames shares the counter
  sg_board_on_ticks(&board, 4);
  const auto msgs = received();
  ASSERT_EQ(msgs.size(), 6u);  // HelloAck, 3 frames, Error, frame
  for (std::size_t i = 0; i < msgs.size(); ++i) EXPECT_EQ(msgs[i].seq, i);
  EXPECT_TRUE(std::holds_alternative<ErrorReport>(msgs[4].payload));
}

// A host that repeats its Hello (the rig does every 50 ms until it gets a HelloAck) restarts
// the session: the console gives the ended session's account and the seq of every HelloAck,
// so that a host can tell the sample frames' numbers from the others'.
TEST_F(BoardLogic, AHelloEndsTheSessionWithItsAccountAndTheConsoleNamesEveryHelloAcksSeq) {
  send(Message{tx_seq++, Hello{}}, 10);
  command(11);
  for (std::uint32_t t = 11; t <= 13; ++t) sg_board_on_ticks(&board, t);
  sg_board_on_ticks(&board, 15);                // tick 14 skipped
  send(Message{tx_seq++, Hello{}}, 15);         // after tick 15's frame
  send(Message{tx_seq++, Hello{}}, 15, 1);      // (a v1 frame: not answered, no seq taken)
  sg_board_on_ticks(&board, 16);
  Message v4{tx_seq++, Hello{4, 0}};
  send(v4, 16);                                  // refused: answered, and no session
  const auto msgs = received();
  std::vector<std::uint16_t> acks, frames;
  for (const Message& m : msgs) (std::holds_alternative<HelloAck>(m.payload) ? acks : frames).push_back(m.seq);
  ASSERT_EQ(acks.size(), 3u);
  EXPECT_EQ(frames, (std::vector<std::uint16_t>{1, 2, 3, 4, 6}));
  const std::vector<std::string> want = {
      "sgfw hello target=host-test protocol=3 tick=10 channels=6 rate_hz=1000 command_timeout_ticks=50 "
      "max_pressure_counts=3400 ack_seq=0\n",
      "sgfw session_end tick=15 last_command_tick=11 hello_tick=10 sampled_tick=15 frames=4 skipped_ticks=1 "
      "overruns=1 commands=1 rejected=0\n",
      "sgfw hello target=host-test protocol=3 tick=15 channels=6 rate_hz=1000 command_timeout_ticks=50 "
      "max_pressure_counts=3400 ack_seq=5\n",
      "sgfw foreign_version tick=15 version=1\n",
      "sgfw session_end tick=16 last_command_tick=15 hello_tick=15 sampled_tick=16 frames=1 skipped_ticks=0 "
      "overruns=0 commands=0 rejected=0\n",
      "sgfw refused_hello tick=16 version=4 ack_seq=7\n"};
  EXPECT_EQ(hal.console, want);
}

TEST_F(BoardLogic, WatchdogVentsOnTheFirstTickMoreThanTheTimeoutAfterTheLastCommand) {
  send(Message{tx_seq++, Hello{}}, 100);
  for (std::uint32_t t = 101; t <= 110; ++t) {
    command(t);
    sg_board_on_ticks(&board, t);
  }
  received();
  const auto frames = framesFor(110, 200);
  ASSERT_EQ(frames.size(), 90u);
  for (const SensorFrame& f : frames) {
    const std::uint32_t tick = f.board_time_us / 1000;
    // vented from tick 161 = last command (110) + timeout (50) + 1, not a tick earlier
    EXPECT_EQ((f.status & kValvesVented) != 0, tick >= 110 + kTimeout + 1) << "tick " << tick;
  }
  EXPECT_EQ(hal.vents, 1);
  EXPECT_EQ(hal.valve[0], 0);
  bool logged = false;
  for (const auto& line : hal.console) logged |= line ==
                "sgfw vent_watchdog tick=161 last_command_tick=110 hello_tick=100 sampled_tick=160 frames=60 "
                "skipped_ticks=0 "
                "overruns=0 commands=10 rejected=0\n";
  EXPECT_TRUE(logged);
  command(201);  // after a vent, commands are ignored until the next Hello
  EXPECT_EQ(hal.valve[0], 0);
  send(Message{tx_seq++, Hello{}}, 202);
  command(203);
  EXPECT_EQ(hal.valve[0], 1365);
  EXPECT_EQ(framesFor(202, 203).back().status, 0);
}

TEST_F(BoardLogic, OverPressureOnRawCountsVentsAndReportsTheChannel) {
  send(Message{tx_seq++, Hello{}}, 0);
  command(1, 4095);
  hal.pressure[4] = kMaxPressure;  // at the limit: still fine
  EXPECT_EQ(framesFor(0, 2).back().status, 0);
  hal.pressure[4] = kMaxPressure + 1;
  sg_board_on_ticks(&board, 3);
  const auto msgs = received();
  ASSERT_EQ(msgs.size(), 2u);
  const auto& e = std::get<ErrorReport>(msgs[0].payload);
  EXPECT_EQ(e.code, SG_ERR_OVER_PRESSURE);
  EXPECT_EQ(e.detail, 4);
  EXPECT_TRUE(std::get<SensorFrame>(msgs[1].payload).status & kValvesVented);
  EXPECT_EQ(hal.console.back(), "sgfw error tick=3 code=513 seq=" + std::to_string(msgs[0].seq) + "\n");
  EXPECT_EQ(hal.vents, 1);
  EXPECT_EQ(hal.valve[4], 0);
}

TEST_F(BoardLogic, VentMessageVentsAndLaterCommandsAreIgnored) {
  send(Message{tx_seq++, Hello{}}, 0);
  command(1, 2000);
  send(Message{tx_seq++, Vent{}}, 2);
  command(3, 2000);
  EXPECT_EQ(hal.vents, 1);
  EXPECT_EQ(hal.valve[0], 0);
  EXPECT_TRUE(framesFor(2, 4).back().status & kValvesVented);
  EXPECT_EQ(board.vent_reason, SG_VENT_COMMAND);
}

TEST_F(BoardLogic, ACommandOfAnotherChannelCountIsRefusedAndDoesNotFeedTheWatchdog) {
  send(Message{tx_seq++, Hello{}}, 0);
  for (std::uint32_t t = 1; t <= 60; ++t) command(t, 1000, 4);  // the board announced 6
  EXPECT_EQ(hal.valve[0], 0);
  EXPECT_EQ(board.counts.rejected, 60u);
  EXPECT_TRUE(framesFor(0, 51).back().status & kValvesVented);
}

TEST_F(BoardLogic, AHostOfAnotherVersionIsRefused) {
  // a CRC-valid frame of version 4: not decoded, not answered
  send(Message{tx_seq++, Hello{4, 0}}, 5, 4);
  EXPECT_TRUE(received().empty());
  EXPECT_EQ(board.counts.foreign_version, 1u);
  // a v3 frame whose Hello says version 1: answered with our version (the host refuses on
  // it) but no session starts
  send(Message{tx_seq++, Hello{1, 0}}, 6);
  const auto msgs = received();
  ASSERT_EQ(msgs.size(), 1u);
  EXPECT_EQ(std::get<HelloAck>(msgs[0].payload).version, kProtocolVersion);
  EXPECT_TRUE(framesFor(6, 20).empty());
  EXPECT_EQ(board.counts.refused_hello, 1u);
  command(21);
  EXPECT_EQ(hal.valve[0], 0);
}

TEST_F(BoardLogic, MissedTicksAreFlaggedAsAdcOverrunNotMadeUp) {
  send(Message{tx_seq++, Hello{}}, 0);
  command(1);
  const auto frames = framesFor(0, 1);
  sg_board_on_ticks(&board, 4);  // ticks 2 and 3 were never sampled
  const auto after = framesFor(4, 5);
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].board_time_us, 4000u);
  EXPECT_EQ(after[0].status & kAdcOverrun, kAdcOverrun);
  EXPECT_EQ(after[1].status & kAdcOverrun, 0);
  // the session's account: every tick since the Hello streamed or counted as skipped
  EXPECT_EQ(board.session.skipped_ticks, 2u);
  EXPECT_EQ(board.session.overruns, 1u);
  EXPECT_EQ(board.session.frames_sent + board.session.skipped_ticks, 5u);
}

// Hostile input: random garbage and mutated frames between valid ones. Every valid command
// that follows a delimiter is applied; nothing else ever is.
TEST_F(BoardLogic, GarbageBetweenFramesIsRefusedAndTheBoardResynchronises) {
  std::mt19937 rng(28);
  send(Message{tx_seq++, Hello{}}, 0);
  for (std::uint32_t t = 1; t <= 2000; ++t) {
    std::vector<std::uint8_t> junk(rng() % 120);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng() % 4 == 0 ? 0 : rng());
    junk.push_back(0);
    sendBytes(junk, t);
    command(t, static_cast<std::uint16_t>(t % 4096));
    sg_board_on_ticks(&board, t);
    ASSERT_EQ(hal.valve[5], t % 4096) << "tick " << t;
  }
  EXPECT_EQ(board.counts.commands, 2000u);
  EXPECT_GT(board.counts.rejected, 1000u);
  EXPECT_EQ(hal.vents, 0);
  for (const Message& m : received())
    if (const auto* f = std::get_if<SensorFrame>(&m.payload)) EXPECT_EQ(f->status & kValvesVented, 0);
}
}  // namespace
