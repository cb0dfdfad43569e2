// RigLoop against the board emulator over a real pty: runs at rate, vents on every way out,
// detects each fault with its typed error, and does not allocate per period.
#include <gtest/gtest.h>

#include <malloc.h>

#include <cstdio>
#include <fstream>

#include "loop_fixture.hpp"

using namespace softgrip;
using namespace softgrip::testing;

// Allocation counter for the calling thread only (the board thread allocates nothing either,
// but gtest's own threads are none of our business).
static thread_local long t_allocs = 0;
void* operator new(std::size_t n) {
  ++t_allocs;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

static long runAndCountAllocations(double seconds, rt::RunSummary* out = nullptr) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  const rt::ReferenceFn ref = zeroReference;
  const long before = t_allocs;
  loop.run(ctrl, ref, seconds, stop);
  const long n = t_allocs - before;
  if (out != nullptr) *out = loop.summary();
  return n;
}

TEST(RigLoop, RunsAtRateTracksTheBoardAndVentsAtTheEnd) {
  // A host stall of this VM (10-100 ms, see docs/rig.md) makes the loop skip periods; such an
  // attempt is repeated, at most 3x, saying so, so that the rate checks below stay strict.
  for (int attempt = 1; attempt <= 3; ++attempt) {
    PtyPair pty;
    BoardThread board(pty.master);
    auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
    const std::string path = ::testing::TempDir() + "rig_loop_log.csv";
    rt::LogWriter log(path);
    rt::RigLoop loop(link, testLoopConfig(), log);
    ConstantController ctrl(1.0);
    std::atomic<bool> stop{false};
    loop.run(ctrl, zeroReference, 0.4, stop);
    const rt::RunSummary& s = loop.summary();
    if (s.periods_skipped > 50 && attempt < 3) {
      std::printf("attempt %d: a host stall skipped %llu periods; repeating\n", attempt,
                  static_cast<unsigned long long>(s.periods_skipped));
      continue;
    }
    EXPECT_EQ(s.fault, rt::Fault::None);
    // 0.4 s of wall time: periods run + periods a stall made it skip (the last skip may jump
    // past the end)
    EXPECT_GE(s.periods + s.periods_skipped, 400);
    EXPECT_LE(s.periods, 400);
    EXPECT_GT(s.periods, 300);
    EXPECT_EQ(ctrl.resets, 1);
    EXPECT_TRUE(s.vent_sent);
    EXPECT_TRUE(s.vent_confirmed);
    EXPECT_EQ(s.frames_rejected, 0u);
    // the plant reached ~1 bar through its 20 ms lag (rate limit 20 bar/s: 50 ms ramp), and
    // the loop saw it: q = 0.5 rad/bar * p within calibration resolution
    EXPECT_NEAR(ctrl.last_q[0], 0.5, 0.01);
    EXPECT_EQ(board.plant().pressure(0), 0.0);  // vented
    std::ifstream f(path);
    std::string line;
    std::getline(f, line);
    EXPECT_EQ(line + "\n", rt::LogWriter::header());
    long rows = 0;
    while (std::getline(f, line)) ++rows;
    EXPECT_EQ(rows, static_cast<long>(s.log_rows));
    EXPECT_GT(rows, 300);
    break;
  }
}

TEST(RigLoop, AllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  const long short_run = runAndCountAllocations(0.1, &a);
  const long long_run = runAndCountAllocations(0.4, &b);
  EXPECT_EQ(a.fault, rt::Fault::None);
  EXPECT_EQ(b.fault, rt::Fault::None);
  EXPECT_GT(b.periods, a.periods + 150);
  EXPECT_EQ(long_run, short_run) << "the loop allocates per period";
}

TEST(RigLoop, WatchdogVentsWithinTimeoutPlusOnePeriod) {
  // This machine is a VM: a host hiccup can starve the stream for >20 ms before the
  // injected stop or delay the vent. Such an attempt is repeated, at most 5x, saying so.
  for (int attempt = 1; attempt <= 5; ++attempt) {
    PtyPair pty;
    io::FaultInjection fi;
    fi.stop_after_s = 0.1;
    BoardThread board(pty.master, fi);
    auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
    rt::LogWriter log("");
    auto cfg = testLoopConfig();
    cfg.watchdog_s = 0.020;
    rt::RigLoop loop(link, cfg, log);
    ConstantController ctrl(0.5);
    std::atomic<bool> stop{false};
    EXPECT_THROW(loop.run(ctrl, zeroReference, 2.0, stop), io::WatchdogTimeout);
    const auto& ev = board.events();
    ASSERT_GT(ev.vent_received_ns, 0);
    if (ev.streaming_stopped_ns == 0 || ev.vent_received_ns <= ev.streaming_stopped_ns) {
      std::printf("attempt %d: the watchdog fired before the injected stop (host hiccup); again\n", attempt);
      continue;
    }
    const double ms = (ev.vent_received_ns - ev.streaming_stopped_ns) / 1e6;
    if (ms > 22.0 && attempt < 5) {
      std::printf("attempt %d: vent %.1f ms after the stop (host stall?); again\n", attempt, ms);
      continue;
    }
    // the last frame was sent one board period before streaming stopped
    EXPECT_LE(ms, 20.0 + 1.0 + 1.0) << "vent " << ms << " ms after the stream stopped";
    EXPECT_GE(ms, 19.0);
    EXPECT_TRUE(loop.summary().vent_sent);
    return;
  }
  FAIL() << "five host stalls in a row";
}

TEST(RigLoop, OutOfRangeReadingIsASensorFaultAndVents) {
  PtyPair pty;
  io::FaultInjection fi;
  fi.out_of_range_at_s = 0.05;
  BoardThread board(pty.master, fi);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  try {
    loop.run(ctrl, zeroReference, 2.0, stop);
    FAIL() << "no SensorFault";
  } catch (const io::SensorFault& e) {
    EXPECT_NE(std::string(e.what()).find("segment 1 flex reading"), std::string::npos) << e.what();
  }
  EXPECT_GT(board.events().vent_received_ns, 0);
}

TEST(RigLoop, WrongProtocolVersionRefusesToStartWithoutCommanding) {
  PtyPair pty;
  io::FaultInjection fi;
  fi.version = io::kProtocolVersion + 1;
  BoardThread board(pty.master, fi);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  EXPECT_THROW(loop.run(ctrl, zeroReference, 1.0, stop), io::VersionMismatch);
  EXPECT_EQ(board.events().commands, 0u);  // not a single valve command
  EXPECT_EQ(ctrl.steps, 0);
}

TEST(RigLoop, NoHandshakeAnswerIsAProtocolError) {
  PtyPair pty;  // nobody on the master side
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  auto cfg = testLoopConfig();
  cfg.handshake_timeout_s = 0.1;
  rt::RigLoop loop(link, cfg, log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  EXPECT_THROW(loop.run(ctrl, zeroReference, 1.0, stop), io::ProtocolError);
  ::close(pty.master);
}

TEST(RigLoop, StopFlagEndsTheRunCleanlyAndVents) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    stop = true;
  });
  try {
    loop.run(ctrl, zeroReference, -1, stop);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  stopper.join();
  EXPECT_EQ(loop.summary().fault, rt::Fault::None);
  EXPECT_GT(board.events().vent_received_ns, 0);
  // the handshake ran inside the 150 ms, so fewer periods than that
  EXPECT_GT(loop.summary().periods, 50);
  EXPECT_LT(loop.summary().periods, 160);
}
