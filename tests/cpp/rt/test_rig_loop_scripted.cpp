// The real RigLoop against scripted boards that break the protocol's sequence and time rules
// in every way a CRC check cannot see (issue: "the board must not be able to steer the
// safety layer"). Host time is a SteppedClock, so the bounds are the documented ones,
// exactly: no retries, no stall allowances.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "scripted_board.hpp"
#include "softgrip/control/input_check.hpp"

using namespace softgrip;
using namespace softgrip::testing;

namespace {

rt::RigLoopConfig cfgWithWatchdog(double watchdog_s, int max_out_of_sequence = 10) {
  rt::RigLoopConfig c = testLoopConfig();
  c.watchdog_s = watchdog_s;
  c.max_out_of_sequence = max_out_of_sequence;
  return c;
}

template <class E>
bool threw(const ScriptedRun& r) {
  if (!r.error) return false;
  try {
    std::rethrow_exception(r.error);
  } catch (const E&) {
    return true;
  } catch (...) {
    return false;
  }
}

// The controller stepped once per admitted frame and never on a refused one: its dt is the
// board time between the frames it stepped on, inside [0.5 period, watchdog].
void expectDtsInRange(const SwingController& c, double watchdog_s) {
  for (double dt : c.dts) {
    EXPECT_GE(dt, 0.0005);
    EXPECT_LE(dt, watchdog_s);
  }
}

}  // namespace

TEST(RigLoopScripted, CleanStreamStepsOncePerFrameOnBoardTime) {
  BoardScript b(300);
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.fault, rt::Fault::None);
  EXPECT_EQ(r.summary.admission.outOfSequence(), 0u);
  EXPECT_EQ(r.summary.frames_lost, 0u);
  ASSERT_GT(c.steps, 200);
  // the controller's time is the board's, since the first frame (frame k: k ms); it steps on
  // the first frame too, right after reset()
  for (std::size_t k = 0; k < c.times.size(); ++k) EXPECT_NEAR(c.times[k], 0.001 * k, 1e-12);
  for (double dt : c.dts) EXPECT_NEAR(dt, 0.001, 1e-12);
  expectSlopeLimitedOnHostTime(valveCommands(r), 20.0, 0.2);
}

TEST(RigLoopScripted, OneFrameStampedInThePastIsRefusedAndTheRunGoesOn) {
  BoardScript b(300);
  b.frames[100].board_time_us -= 3'000'000;  // a replayed stamp, a wrapped counter: ~4295 s as unsigned
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.admission.time_not_advancing, 1u);
  EXPECT_EQ(r.summary.admission.outOfSequence(), 1u);
  expectDtsInRange(c, 0.2);
  expectSlopeLimitedOnHostTime(valveCommands(r), 20.0, 0.2);
  EXPECT_EQ(c.steps, static_cast<long>(r.summary.frames_ok));  // one step per admitted frame
}

TEST(RigLoopScripted, BoardClockSteppingBackForGoodIsAProtocolErrorAfterTheConfiguredCount) {
  BoardScript b(300);
  for (int k = 100; k < 300; ++k) b.frames[k].board_time_us -= 50'000;  // clock reset by 50 ms
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25, cfgWithWatchdog(0.2, 10));
  EXPECT_TRUE(threw<io::ProtocolError>(r));
  EXPECT_EQ(r.summary.fault, rt::Fault::Protocol);
  EXPECT_EQ(r.summary.admission.time_not_advancing, 11u);  // the 11th is one too many
  EXPECT_NE(r.summary.fault_message.find("safety.max_out_of_sequence = 10"), std::string::npos);
  expectDtsInRange(c, 0.2);
  expectSlopeLimitedOnHostTime(valveCommands(r), 20.0, 0.2);
  EXPECT_TRUE(r.summary.vent_sent);
}

TEST(RigLoopScripted, BoardClockJumpingAheadIsRefusedAndNeverSteppedOn) {
  BoardScript b(300);
  for (int k = 100; k < 300; ++k) b.frames[k].board_time_us += 5'000'000;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25, cfgWithWatchdog(0.05, 1000));
  // refused frames do not feed the watchdog: it fires watchdog + one period after the last
  // admitted frame was read (frames 100..150 refused by then)
  EXPECT_TRUE(threw<io::WatchdogTimeout>(r));
  EXPECT_EQ(r.summary.admission.time_jumps, 51u);
  EXPECT_EQ(c.steps, 100);
  expectDtsInRange(c, 0.05);
  expectSlopeLimitedOnHostTime(valveCommands(r), 20.0, 0.05);
}

TEST(RigLoopScripted, ReplayedFramesAreRefusedAndNotCountedLost) {
  BoardScript b(300);
  // frames 40..44 once more, after frame 150 (same bytes: seq and time from the past)
  for (int k = 0; k < 5; ++k) {
    BoardScript::Frame f = b.frames[40 + k];
    f.at_ns = b.frames[150].at_ns + 1000 + k;
    b.frames.insert(b.frames.begin() + 151 + k, f);
  }
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.admission.replayed, 5u);
  EXPECT_EQ(r.summary.frames_lost, 0u);  // it was 65k+ before (the replay re-based the sequence)
  expectDtsInRange(c, 0.2);
  expectSlopeLimitedOnHostTime(valveCommands(r), 20.0, 0.2);
}

TEST(RigLoopScripted, ReorderedFramesAreLateNotLost) {
  BoardScript b(300);
  std::swap(b.frames[100].at_ns, b.frames[101].at_ns);  // 101 arrives first
  std::swap(b.frames[100], b.frames[101]);
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.admission.reordered, 1u);
  EXPECT_EQ(r.summary.frames_lost, 0u);
  expectDtsInRange(c, 0.2);
}

TEST(RigLoopScripted, DuplicatesAreRefused) {
  BoardScript b(300);
  for (int k = 0; k < 3; ++k) {
    BoardScript::Frame f = b.frames[120];
    f.at_ns += 1 + k;
    b.frames.insert(b.frames.begin() + 121 + k, f);
  }
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.admission.duplicates, 3u);
  EXPECT_EQ(r.summary.frames_lost, 0u);
}

TEST(RigLoopScripted, FrozenBoardRepeatingOneFrameDoesNotFeedTheWatchdog) {
  BoardScript b(100);
  for (int k = 100; k < 400; ++k) {  // frame 99 again every millisecond
    BoardScript::Frame f = b.frames[99];
    f.at_ns = b.start_ns + k * kMs + 300'000;
    b.frames.push_back(f);
  }
  SwingController c(1.5);
  const double watchdog = 0.020;
  const ScriptedRun r = runScript(b, c, 0.35, cfgWithWatchdog(watchdog, 100000));
  EXPECT_TRUE(threw<io::WatchdogTimeout>(r));
  // Frame 99 was read at the wake-up 100 ms after the loop's start; the watchdog is checked
  // each period, so the vent goes out at the first wake-up more than 20 ms later: 21 ms.
  const std::int64_t last_read = b.start_ns + 100 * kMs;
  std::int64_t vent_at = 0;
  for (const rt::SentMessage& m : r.sent)
    if (std::holds_alternative<io::Vent>(m.message.payload) && vent_at == 0) vent_at = m.at_ns;
  EXPECT_EQ(vent_at - last_read, 21 * kMs);
  EXPECT_GE(r.summary.admission.duplicates, 20u);
}

// The board stops streaming for good (frames 0..99, then nothing). Frame 99 is read at the
// wake-up 100 ms after the loop's start; the watchdog fires at the first wake-up more than
// watchdog_ms after that one, 21 ms later, and the Vent is written in that same period (no
// command first). The pty test (RigLoop.WatchdogVentsWhenTheBoardStopsStreaming) checks only
// what a real clock allows.
TEST(RigLoopScripted, BoardThatStopsStreamingIsVentedAtTheFirstWakeUpPastTheWatchdog) {
  BoardScript b(100);
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.35, cfgWithWatchdog(0.020));
  ASSERT_TRUE(threw<io::WatchdogTimeout>(r));
  const std::int64_t last_read = b.start_ns + 100 * kMs;
  std::int64_t vent_at = 0, last_command_at = 0;
  for (const rt::SentMessage& m : r.sent) {
    if (std::holds_alternative<io::Vent>(m.message.payload)) {
      vent_at = m.at_ns;
      break;
    }
    if (std::holds_alternative<io::ValveCommand>(m.message.payload)) last_command_at = m.at_ns;
  }
  EXPECT_EQ(vent_at - last_read, 21 * kMs);
  EXPECT_EQ(vent_at - last_command_at, kMs);  // the period before commanded; the firing one vents
  EXPECT_NE(r.summary.fault_message.find("no valid sensor frame for 21.000 ms (watchdog 20.0 ms)"), std::string::npos)
      << r.summary.fault_message;
  EXPECT_EQ(r.summary.vent_after_fault_ms, 0.0);  // (the clock stands still between the two)
}

// A host stall after the stop (the wake-up due 9 ms after the one that read the last frame
// comes 40 ms late):
// the watchdog fires at the first wake-up after it, and its message names the whole silence,
// longer than the watchdog: a stall can lengthen the time to the vent, never shorten it.
TEST(RigLoopScripted, AHostStallAfterTheStopDelaysTheVentToTheNextWakeUp) {
  BoardScript b(100);
  SwingController c(1.5);
  std::vector<std::int64_t> late(300, 0);
  late[110] = 40 * kMs;  // (wake-up k is due k - 1 ms after the script's start)
  const ScriptedRun r = runScript(b, c, 0.35, cfgWithWatchdog(0.020), late);
  ASSERT_TRUE(threw<io::WatchdogTimeout>(r));
  std::int64_t vent_at = 0;
  for (const rt::SentMessage& m : r.sent)
    if (std::holds_alternative<io::Vent>(m.message.payload) && vent_at == 0) vent_at = m.at_ns;
  EXPECT_EQ(vent_at - (b.start_ns + 100 * kMs), (9 + 40) * kMs);
  EXPECT_NE(r.summary.fault_message.find("no valid sensor frame for 49.000 ms"), std::string::npos)
      << r.summary.fault_message;
}

// A run's duration is host time: deadlines skipped after an overrun do not extend it. One
// wake-up 30 ms late (a host stall) is one overrun, and the deadlines it passed are skipped,
// not run back to back: run + skipped = the run's 250 deadlines.
TEST(RigLoopScripted, ARunLastsItsDurationAndSkipsTheDeadlinesAStallPassed) {
  BoardScript b(300);
  std::vector<std::int64_t> late(300, 0);
  late[100] = 30 * kMs;
  ConstantController c(0.5);
  const ScriptedRun r = runScript(b, c, 0.25, cfgWithWatchdog(0.2), late);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.overruns, 1);
  EXPECT_EQ(r.summary.periods_skipped, 29);
  EXPECT_EQ(r.summary.periods + r.summary.periods_skipped, 250);
}

TEST(RigLoopScripted, FrozenBoardIsAProtocolErrorWithTheDefaultCount) {
  BoardScript b(100);
  for (int k = 100; k < 400; ++k) {
    BoardScript::Frame f = b.frames[99];
    f.at_ns = b.start_ns + k * kMs + 300'000;
    b.frames.push_back(f);
  }
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.35, cfgWithWatchdog(0.2));
  EXPECT_TRUE(threw<io::ProtocolError>(r));
  EXPECT_EQ(r.summary.admission.duplicates, 11u);
}

TEST(RigLoopScripted, HeartbeatsShareTheSequenceAndAreNotLosses) {
  BoardScript b(300);
  // a Heartbeat after every 10th frame takes the next seq; the frames after it move on by one
  std::uint16_t shift = 0;
  for (std::size_t k = 0; k < b.frames.size(); ++k) {
    b.frames[k].seq = static_cast<std::uint16_t>(b.frames[k].seq + shift);
    if (k % 10 == 9) {
      ++shift;
      b.extra.push_back({b.frames[k].at_ns + 100, io::kProtocolVersion,
                         io::Message{static_cast<std::uint16_t>(b.frames[k].seq + 1), io::Heartbeat{}}});
    }
  }
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.frames_lost, 0u);
  EXPECT_EQ(r.summary.admission.outOfSequence(), 0u);
}

TEST(RigLoopScripted, ForeignVersionFrameMidRunIsAVersionMismatch) {
  BoardScript b(300);
  b.frames[150].version = io::kProtocolVersion + 1;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_TRUE(threw<io::VersionMismatch>(r));
  EXPECT_EQ(r.summary.fault, rt::Fault::Version);
  EXPECT_TRUE(r.summary.vent_sent);
}

// The handshake refuses a board that cannot serve the run, before any valve command.
namespace {
bool anyValveCommand(const ScriptedRun& r) {
  for (const rt::SentMessage& m : r.sent)
    if (std::holds_alternative<io::ValveCommand>(m.message.payload)) return true;
  return false;
}
std::string what(const ScriptedRun& r) {
  try {
    std::rethrow_exception(r.error);
  } catch (const std::exception& e) {
    return e.what();
  }
}
}  // namespace

TEST(RigLoopScripted, AV1OrV2BoardIsRefusedAtItsHelloAckWithoutAValveCommand) {
  for (std::uint8_t version : {1, 2}) {
    BoardScript b(100);
    b.hello_ack_version = version;  // (the frame's version byte is what the host judges)
    b.hello_ack.version = version;
    SwingController c(1.5);
    const ScriptedRun r = runScript(b, c, 0.05);
    ASSERT_TRUE(threw<io::VersionMismatch>(r));
    EXPECT_NE(what(r).find("the board v" + std::to_string(version) + " (update the board's firmware to protocol v3"),
              std::string::npos) << what(r);
    EXPECT_EQ(r.summary.fault, rt::Fault::Version);
    EXPECT_FALSE(anyValveCommand(r));
    EXPECT_TRUE(r.summary.vent_sent);
  }
}

// The summary names the board as its HelloAck does (the build target, then the counts).
TEST(RigLoopScripted, TheSummaryNamesTheBoardItsHelloAckDescribes) {
  BoardScript b(100);
  ASSERT_TRUE(b.hello_ack.setTarget("bench-board-7"));
  b.hello_ack.n_flex = 4, b.hello_ack.n_pressure = 5, b.hello_ack.n_valves = 6;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.05);
  EXPECT_EQ(r.summary.board, "bench-board-7 (protocol v3, 4 flex, 5 pressure, 6 valve channels, 1000 Hz)");
  EXPECT_EQ(r.summary.report().rfind("board              bench-board-7 (protocol v3", 0), 0u);
}

TEST(RigLoopScripted, ABoardWithFewerChannelsThanTheSegmentsUseIsRefused) {
  // testLoopConfig: segments 1 and 2 on flex, pressure and valve channels 0 and 1
  for (int kind = 0; kind < 3; ++kind) {
    BoardScript b(100);
    (kind == 0 ? b.hello_ack.n_flex : kind == 1 ? b.hello_ack.n_pressure : b.hello_ack.n_valves) = 1;
    SwingController c(1.5);
    const ScriptedRun r = runScript(b, c, 0.05);
    ASSERT_TRUE(threw<io::ProtocolError>(r)) << kind;
    EXPECT_FALSE(threw<io::VersionMismatch>(r));
    const char* name[] = {"flex", "pressure", "valve"};
    EXPECT_NE(what(r).find(std::string("serves 1 ") + name[kind] + " channels (0..0), segment 2 is configured on " +
                           name[kind] + " channel 1"),
              std::string::npos)
        << what(r);
    EXPECT_FALSE(anyValveCommand(r)) << kind;
    EXPECT_TRUE(r.summary.vent_sent);
  }
}

TEST(RigLoopScripted, EveryCommandCarriesTheBoardsValveCount) {
  BoardScript b(100);
  b.hello_ack.n_valves = io::kMaxChannels;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.05);
  EXPECT_FALSE(r.error);
  int commands = 0;
  for (const rt::SentMessage& m : r.sent)
    if (const auto* v = std::get_if<io::ValveCommand>(&m.message.payload)) {
      ++commands;
      EXPECT_EQ(v->channels, io::kMaxChannels);
    }
  EXPECT_GT(commands, 0);
}

TEST(RigLoopScripted, ErrorReportFromTheBoardIsAProtocolError) {
  BoardScript b(300);
  b.extra.push_back({b.frames[150].at_ns + 100, io::kProtocolVersion, io::Message{151, io::ErrorReport{0x0101, 1}}});
  for (std::size_t k = 150; k < b.frames.size(); ++k) ++b.frames[k].seq;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_TRUE(threw<io::ProtocolError>(r));
  EXPECT_NE(r.summary.fault_message.find("board reported error code 257 detail 1"), std::string::npos)
      << r.summary.fault_message;
}

TEST(RigLoopScripted, AdcOverrunFramesAreCountedAndNotSteppedOn) {
  BoardScript b(300);
  for (int k = 100; k < 105; ++k) b.frames[k].status = io::kAdcOverrun;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.admission.adc_overruns, 5u);
  EXPECT_EQ(r.summary.frames_lost, 0u);
  expectDtsInRange(c, 0.2);
  // the step after the overruns covers them: 6 ms of board time
  EXPECT_NE(std::find_if(c.dts.begin(), c.dts.end(), [](double d) { return std::abs(d - 0.006) < 1e-12; }),
            c.dts.end());
}

TEST(RigLoopScripted, BoardVentingOnItsOwnIsAProtocolError) {
  BoardScript b(300);
  for (std::size_t k = 150; k < b.frames.size(); ++k) b.frames[k].status = io::kValvesVented;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_TRUE(threw<io::ProtocolError>(r));
  EXPECT_NE(r.summary.fault_message.find("vented on its own"), std::string::npos);
}

TEST(RigLoopScripted, HostStallLongerThanTheWatchdogIsNotSteppedOn) {
  // The host sleeps 30 ms past one deadline (watchdog 20 ms) while the board streams on:
  // the frames waiting are admitted (the board is alive), but the controller is not handed
  // a 30 ms dt, and the command after the stall moves at most r * watchdog.
  BoardScript b(300);
  std::vector<std::int64_t> late(300, 0);
  late[100] = 30 * kMs;
  SwingController c(1.5);
  const ScriptedRun r = runScript(b, c, 0.25, cfgWithWatchdog(0.020), late);
  EXPECT_FALSE(r.error);
  EXPECT_EQ(r.summary.controller_dt_refused, 1u);
  expectDtsInRange(c, 0.020);
  expectSlopeLimitedOnHostTime(valveCommands(r), 20.0, 0.020);
}

TEST(RigLoopScripted, CommandsAboveThePressureLimitAreClampedToIt) {
  BoardScript b(300);
  ConstantController c(5.0);  // p_max is 1.5 bar
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  const std::vector<Command> cmds = valveCommands(r);
  ASSERT_GT(cmds.size(), 150u);
  double top = 0;
  for (const Command& m : cmds) top = std::max({top, m.bar[0], m.bar[1]});
  EXPECT_LE(top, 1.5 + 1.0 / 1365);
  EXPECT_NEAR(cmds.back().bar[0], 1.5, 1.0 / 1365);  // reached after the 75 ms ramp
  EXPECT_GT(r.summary.commands_clamped, 0);
}

TEST(RigLoopScripted, EveryWayOutSendsVentThreeTimesWithAZeroCommand) {
  BoardScript b(300);
  ConstantController c(1.0);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  std::size_t first_vent = r.sent.size();
  for (std::size_t i = 0; i < r.sent.size(); ++i)
    if (std::holds_alternative<io::Vent>(r.sent[i].message.payload)) {
      first_vent = i;
      break;
    }
  ASSERT_LT(first_vent, r.sent.size());
  int vents = 0, zeros = 0;
  for (std::size_t i = first_vent; i < r.sent.size(); ++i) {
    if (std::holds_alternative<io::Vent>(r.sent[i].message.payload)) ++vents;
    if (const auto* v = std::get_if<io::ValveCommand>(&r.sent[i].message.payload)) {
      EXPECT_EQ(v->valve[0], 0);
      EXPECT_EQ(v->valve[1], 0);
      ++zeros;
    }
  }
  EXPECT_EQ(vents, 3);
  EXPECT_EQ(zeros, 3);
}

// A link that stays full at the end of the run (the board reads more slowly than the host
// wrote) refuses the Vent at first; it is offered again until there is room, not given up.
TEST(RigLoopScripted, TheVentWaitsForRoomOnAFullLinkAndGoesOutThreeTimes) {
  BoardScript b(300);
  b.link_full_from_ns = b.start_ns + 240 * kMs;  // (the run of 0.25 s ends at ~250 ms)
  b.link_full_until_ns = b.start_ns + 640 * kMs;
  ConstantController c(1.0);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_TRUE(r.summary.vent_sent);
  int vents = 0;
  for (const rt::SentMessage& m : r.sent) {
    EXPECT_TRUE(m.at_ns < b.link_full_from_ns || m.at_ns >= b.link_full_until_ns);
    if (std::holds_alternative<io::Vent>(m.message.payload)) {
      EXPECT_GE(m.at_ns, b.link_full_until_ns);
      EXPECT_LT(m.at_ns, b.link_full_until_ns + 10 * kMs);  // offered again every 5 ms of reading
      ++vents;
    }
  }
  EXPECT_EQ(vents, 3);
}

// The same link full for good: after 1 s of offering it the loop ends without a Vent sent
// (the board's own watchdog vents), and says so.
TEST(RigLoopScripted, AVentThatNeverFindsRoomIsReportedNotSent) {
  BoardScript b(300);
  b.link_full_from_ns = b.start_ns + 240 * kMs;
  b.link_full_until_ns = b.start_ns + 10000 * kMs;
  ConstantController c(1.0);
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_FALSE(r.error);
  EXPECT_FALSE(r.summary.vent_sent);
  EXPECT_TRUE(r.sent.empty() || r.sent.back().at_ns < b.link_full_from_ns);
}

namespace {
class FaultingController : public ConstantController {
 public:
  FaultingController() : ConstantController(0.5) {}
  ControllerFault fault() const override { return steps >= 50 ? ControllerFault::NonFiniteMeasurement : ControllerFault::Ok; }
};
}  // namespace

TEST(RigLoopScripted, ControllerFaultIsASensorFaultAndVents) {
  BoardScript b(300);
  FaultingController c;
  const ScriptedRun r = runScript(b, c, 0.25);
  EXPECT_TRUE(threw<io::SensorFault>(r));
  EXPECT_NE(r.summary.fault_message.find("controller reported fault"), std::string::npos);
  EXPECT_TRUE(r.summary.vent_sent);
  EXPECT_EQ(c.steps, 50);
}

namespace {
// Checks its inputs as every real controller does (control/input_check.hpp) and records the
// controller time of each step.
class CheckingController : public ConstantController {
 public:
  CheckingController() : ConstantController(0.5) {}
  const Vec<2>& step(double dt, const MeasurementT<2>& m, const ReferenceT<2>& r) override {
    times.push_back(m.t);
    fault_ = checkControllerInputs(dt, m, r);
    ConstantController::step(dt, m, r);
    if (fault_ != ControllerFault::Ok) zero_.setZero();
    return fault_ == ControllerFault::Ok ? u_ : zero_;
  }
  ControllerFault fault() const override { return fault_; }
  std::vector<double> times;

 private:
  ControllerFault fault_ = ControllerFault::Ok;
  Vec2 zero_ = Vec2::Zero();
};
}  // namespace

// A reference that turns non-finite is the reference generator's fault, not a sensor's: its
// own fault (exit code 9 in softgrip-rig), vented in the period that sees it. A loop that
// still reported it as a SensorFault, or kept commanding, fails here.
TEST(RigLoopScripted, NonFiniteReferenceIsAReferenceFaultAndVents) {
  BoardScript b(300);
  CheckingController c;
  constexpr double kBadFrom = 0.05;  // [s] controller time
  const rt::ReferenceFn nan_from = [](double t, ReferenceT<2>& r) {
    zeroReference(t, r);
    if (t >= kBadFrom) r.dq[1] = std::numeric_limits<double>::quiet_NaN();
  };
  const ScriptedRun r = runScript(b, c, 0.25, testLoopConfig(), {}, nan_from);
  EXPECT_TRUE(threw<rt::ReferenceFault>(r));
  EXPECT_FALSE(threw<io::SensorFault>(r));
  EXPECT_EQ(r.summary.fault, rt::Fault::Reference);
  EXPECT_STREQ(rt::faultName(r.summary.fault), "ReferenceFault");
  EXPECT_NE(r.summary.fault_message.find("non-finite reference"), std::string::npos) << r.summary.fault_message;
  EXPECT_TRUE(r.summary.vent_sent);
  // The loop stopped at the first step given the bad reference: the step before was fine.
  ASSERT_GE(c.times.size(), 2u);
  EXPECT_GE(c.times.back(), kBadFrom);
  EXPECT_LT(c.times[c.times.size() - 2], kBadFrom);
  // No valve command after that step opened a chamber: the next thing sent is the Vent.
  const std::vector<Command> cmds = valveCommands(r);
  ASSERT_FALSE(cmds.empty());
  // This board sends a frame every period, so after the first frame every period steps the
  // controller: one command per fine step, none in the period of the bad one.
  EXPECT_EQ(cmds.size(), c.times.size() - 1);
}
