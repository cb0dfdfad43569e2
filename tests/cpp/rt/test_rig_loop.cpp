// RigLoop against the board emulator over a real pty: runs at rate, vents on every way out,
// detects each fault with its typed error, and does not allocate per period.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "softgrip/control/cartesian_adaptive_controller.hpp"
#include "softgrip/io/monotonic_clock.hpp"
#include "softgrip/io/tip_receiver.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "../heap_allocations.hpp"
#include "loop_fixture.hpp"

using namespace softgrip;
using namespace softgrip::testing;

// Allocations of the calling thread only, malloc included (heap_allocations.hpp; the board
// thread allocates nothing either, but gtest's own threads are none of our business).

static long runAndCountAllocations(double seconds, rt::RunSummary* out = nullptr) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  // a controller with signals: copying them into each row must not allocate either
  SignalController ctrl(0.5);
  rt::LogWriter log("", ctrl.signals().names());
  rt::RigLoop loop(link, testLoopConfig(), log);
  std::atomic<bool> stop{false};
  const rt::ReferenceFn ref = zeroReference;
  const long n =
      softgrip::test::heapAllocationsDuring([&] { loop.run(ctrl, ref, seconds, stop); });
  if (out != nullptr) *out = loop.summary();
  return n;
}

// Splits one CSV line (the log has no quoting).
static std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

static double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// CPU time the hypervisor ran others on this VM's vCPUs, summed over the vCPUs [ms]: the
// "steal" field of /proc/stat (kernel accounting, independent of the loop; 0 where absent).
static double stolenMs() {
  std::ifstream f("/proc/stat");
  std::string cpu;
  long long user, nice, system, idle, iowait, irq, softirq, steal = 0;
  if (!(f >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal) || cpu != "cpu")
    return 0.0;
  return 1000.0 * static_cast<double>(steal) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct RateRows {
  long rows = 0, late = 0, gaps = 0;
  bool last_overrun = false;
  std::vector<double> latency, exec;
};

// Reads the log's rows, checking on each: its deadline (t - latency) lies on the 1 ms grid
// from the start, deadlines are skipped only after an overrun, and the overrun flag says
// whether the period ran past its deadline.
static RateRows readRateRows(const std::string& path, const std::string& header) {
  RateRows r;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line + "\n", header);
  long prev_k = -1;
  while (std::getline(f, line)) {
    const std::vector<std::string> v = csvFields(line);
    EXPECT_EQ(v.size(), 15u) << line;
    if (v.size() != 15u) break;
    const double t_us = std::stod(v[0]) * 1e6, latency = std::stod(v[9]), exec = std::stod(v[10]);
    const bool overrun = v[12] == "1";
    const double deadline = t_us - latency;  // [us] from the start
    const long k = std::lround(deadline / 1000.0);
    EXPECT_NEAR(deadline, 1000.0 * k, 2.0) << "row " << r.rows << " off the 1 ms grid: " << line;
    if (prev_k >= 0) {
      EXPECT_GT(k, prev_k) << line;
      if (k - prev_k > 1) EXPECT_TRUE(r.last_overrun) << "deadlines skipped after a period on time, row " << r.rows;
      r.gaps += k - prev_k - 1;
    }
    if (std::abs(latency + exec - 1000.0) > 1.0)  // (the log rounds both to 0.1 us)
      EXPECT_EQ(overrun, latency + exec > 1000.0) << "overrun flag, row " << r.rows << ": " << line;
    if (latency > 500.0 || exec > 500.0) ++r.late;
    r.latency.push_back(latency), r.exec.push_back(exec);
    prev_k = k, r.last_overrun = overrun;
    ++r.rows;
  }
  return r;
}

// A constant controller whose 100th step takes 3.5 ms: one overrun, and at least 3 deadlines
// skipped, in every run, so that the skip accounting is checked on a quiet machine too.
class SlowOnceController : public ConstantController {
 public:
  using ConstantController::ConstantController;
  const Vec<2>& step(double dt, const MeasurementT<2>& m, const ReferenceT<2>& r) override {
    const Vec<2>& u = ConstantController::step(dt, m, r);
    if (steps == 100) {
      const auto t0 = std::chrono::steady_clock::now();
      while (std::chrono::steady_clock::now() - t0 < std::chrono::microseconds(3500)) {
      }
    }
    return u;
  }
};

// The rate, read from the log's host times (not from the loop's counters). This VM's host
// runs other machines on its vCPUs (steal time, /proc/stat: 5-20 % of the CPU in a bad
// minute, stalls of 10-100 ms); a stall makes any loop skip deadlines. So the accounting is
// checked exactly on every attempt:
// - the deadlines of the rows (t - latency) lie on the 1 ms grid;
// - the grid points missing between rows are exactly the periods skipped;
// - a skip comes only after a row flagged as an overrun, one that ran past its period.
// The loop's own timeliness is judged on the first attempt during which the host stole no
// CPU time (at most one 10 ms accounting tick): the median row wakes and finishes well
// within the period, and at most 5 % of the rows take more than half a period (0-2 % seen
// on steal-free runs). The controller's one slow step makes every run skip deadlines. A loop
// at half rate, one that spins 3 ms every 10th period (10 % of its rows late) and one that
// does not count its skips fail. Up to 5 attempts; each prints its steal and counts.
TEST(RigLoop, RunsAtRateTracksTheBoardAndVentsAtTheEnd) {
  for (int attempt = 1; attempt <= 5; ++attempt) {
    PtyPair pty;
    BoardThread board(pty.master);
    auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
    const std::string path = ::testing::TempDir() + "rig_loop_log.csv";
    rt::LogWriter log(path);
    rt::RigLoop loop(link, testLoopConfig(), log);
    SlowOnceController ctrl(1.0);
    std::atomic<bool> stop{false};
    const double stolen0 = stolenMs();
    loop.run(ctrl, zeroReference, 0.4, stop);
    const double stolen = stolenMs() - stolen0;
    const rt::RunSummary& s = loop.summary();
    EXPECT_EQ(s.fault, rt::Fault::None);
    // 0.4 s of wall time: periods run + periods skipped (the last skip may jump past the end)
    EXPECT_GE(s.periods + s.periods_skipped, 400);
    EXPECT_LE(s.periods, 400);
    EXPECT_EQ(ctrl.resets, 1);
    EXPECT_TRUE(s.vent_sent);
    EXPECT_TRUE(s.vent_confirmed);
    EXPECT_EQ(s.frames_rejected, 0u);
    // the plant reached ~1 bar through its 20 ms lag (rate limit 20 bar/s: 50 ms ramp), and
    // the loop saw it: q = 0.5 rad/bar * p within calibration resolution
    EXPECT_NEAR(ctrl.last_q[0], 0.5, 0.01);
    EXPECT_EQ(board.plant().pressure(0), 0.0);  // vented
    const RateRows r = readRateRows(path, log.header());
    EXPECT_EQ(r.rows, static_cast<long>(s.log_rows));
    EXPECT_GT(r.rows, 20);
    // skipped = the grid points missing between rows, plus those an overrun of the last row
    // jumped past the end
    EXPECT_LE(r.gaps, s.periods_skipped);
    if (!r.last_overrun) EXPECT_EQ(r.gaps, s.periods_skipped);
    EXPECT_GE(r.gaps, 3);  // the slow step's own (more after host stalls)
    std::printf("attempt %d: host steal %.0f ms; %ld rows, %lld skipped, %ld late, median latency "
                "%.0f us, exec %.0f us\n", attempt, stolen, r.rows, static_cast<long long>(s.periods_skipped),
                r.late, median(r.latency), median(r.exec));
    if (stolen > 10.0) continue;
    EXPECT_LT(median(r.latency), 200.0) << "us";
    EXPECT_LT(median(r.exec), 200.0) << "us";
    EXPECT_LE(r.late, r.rows / 20) << r.late << " of " << r.rows << " rows woke or ran late";
    return;
  }
  std::printf("the host stole CPU time during every attempt: the loop's timeliness was not judged "
              "(the accounting was, on each)\n");
}

TEST(LogWriter, HeaderHasOneSanitisedColumnPerControllerSignal) {
  const rt::LogWriter log("", {"s_1", "V_hat", "t seen [s]", ""});
  const std::vector<std::string> cols = csvFields(log.header().substr(0, log.header().size() - 1));
  ASSERT_EQ(cols.size(), 15u + 4u);
  EXPECT_EQ(cols[14], "seq");  // the fixed columns first, unchanged
  EXPECT_EQ(cols[15], "ctrl_s_1");
  EXPECT_EQ(cols[16], "ctrl_V_hat");
  EXPECT_EQ(cols[17], "ctrl_t_seen__s_");
  EXPECT_EQ(cols[18], "ctrl_signal_4");
  EXPECT_EQ(log.signalCount(), 4);
  EXPECT_EQ(rt::LogWriter("").header(),
            "t,p_cmd_1,p_1,q_1,p_cmd_2,p_2,q_2,qd_1,qd_2,latency_us,exec_us,frame_age_us,overrun,"
            "board_time_us,seq\n");
}

TEST(LogWriter, RefusesMoreSignalsThanARowCarries) {
  std::vector<std::string> names;
  for (int i = 0; i <= rt::kMaxLogSignals; ++i) names.push_back("x" + std::to_string(i));
  try {
    rt::LogWriter log("", names);
    FAIL() << "33 signals accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 64"), std::string::npos) << e.what();
  }
  names.pop_back();
  EXPECT_EQ(rt::LogWriter("", names).signalCount(), rt::kMaxLogSignals);
}

TEST(LogWriter, RefusesSignalsThatGiveTheSameColumn) {
  try {
    rt::LogWriter log("", {"a b", "a_b"});
    FAIL() << "duplicate column accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ctrl_a_b"), std::string::npos) << e.what();
  }
}

TEST(RigLoop, LogRowsCarryTheControllerSignalsOfTheirPeriod) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  const std::string path = ::testing::TempDir() + "rig_loop_signals.csv";
  SignalController ctrl(1.0);
  rt::LogWriter log(path, ctrl.signals().names());
  rt::RigLoop loop(link, testLoopConfig(), log);
  std::atomic<bool> stop{false};
  loop.run(ctrl, zeroReference, 0.3, stop);
  ASSERT_EQ(loop.summary().fault, rt::Fault::None);
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  const std::vector<std::string> head = csvFields(line);
  ASSERT_EQ(head.size(), 19u);
  EXPECT_EQ(head[15], "ctrl_q_seen_1");
  EXPECT_EQ(head[16], "ctrl_q_seen_2");
  EXPECT_EQ(head[17], "ctrl_steps");
  EXPECT_EQ(head[18], "ctrl_t_seen__s_");
  long rows = 0;
  double prev_steps = 0, prev_seq = -1, last_steps = 0;
  while (std::getline(f, line)) {
    const std::vector<std::string> v = csvFields(line);
    ASSERT_EQ(v.size(), 19u) << line;
    const double q1 = std::stod(v[3]), q2 = std::stod(v[6]), seq = std::stod(v[14]);
    // the angles the controller saw are the ones logged from the measurement (%.6f there)
    EXPECT_NEAR(std::stod(v[15]), q1, 1e-6) << line;
    EXPECT_NEAR(std::stod(v[16]), q2, 1e-6) << line;
    // one step per new sensor frame, none in a stale period (values held)
    const double steps = std::stod(v[17]);
    EXPECT_EQ(steps - prev_steps, seq != prev_seq ? 1.0 : 0.0) << "row " << rows << ": " << line;
    prev_steps = steps, prev_seq = seq, last_steps = steps;
    ++rows;
  }
  // enough rows for the checks above (the rate is RunsAtRate's: a host stall may take some)
  EXPECT_EQ(rows, static_cast<long>(loop.summary().log_rows));
  EXPECT_GT(rows, 20);
  EXPECT_EQ(last_steps, double(ctrl.steps));
}

TEST(RigLoop, RefusesALogOpenedForOtherSignalsBeforeSendingAnything) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");  // opened for no signals
  rt::RigLoop loop(link, testLoopConfig(), log);
  SignalController ctrl(0.5);
  std::atomic<bool> stop{false};
  try {
    loop.run(ctrl, zeroReference, 0.2, stop);
    FAIL() << "mismatched log accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has 4"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ctrl.steps, 0);
  EXPECT_EQ(board.events().commands, 0u);
}

// The long run lasts 1.2 s of wall time, not 0.4: with the host stealing most of the CPU
// (measured: 147 of 400 periods run in 0.4 s, 46 of 100 in 0.1 s) 0.4 s was not always 150
// periods more than the short run, and then the count compared nothing. The premise is
// still asserted.
TEST(RigLoop, AllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  const long short_run = runAndCountAllocations(0.1, &a);
  const long long_run = runAndCountAllocations(1.2, &b);
  EXPECT_EQ(a.fault, rt::Fault::None);
  EXPECT_EQ(b.fault, rt::Fault::None);
  EXPECT_GT(b.periods, a.periods + 150);
  EXPECT_EQ(long_run, short_run) << "the loop allocates per period";
}

// A fingertip run: the Cartesian adaptive controller, tips over real loopback UDP at 60 Hz
// from a thread started outside the counted region (it sends one pre-encoded datagram
// buffer, re-stamped in place: no allocation of its own).
static long runTipAndCountAllocations(double seconds, rt::RunSummary* out) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  CartesianAdaptiveController2 ctrl(FingerModel2::thesis());
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Tip);
  io::TipReceiver tips("127.0.0.1:0");
  rt::RigLoop loop(link, testLoopConfig(), log);
  loop.setTipSource(&tips);
  std::atomic<bool> stop{false}, sending{true};
  std::thread tracker([&] {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(tips.port()));
    inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    io::TipSample s;
    s.status = io::TipStatus::Valid, s.x = 0.09f, s.y = 0.08f, s.quality_um = 10;
    std::uint8_t buf[io::kTipDatagramSize];
    for (std::uint32_t seq = 0; sending.load(); ++seq) {
      s.seq = seq;
      s.capture_time_us = static_cast<std::uint64_t>(io::monotonicNs() / 1000);
      ::sendto(fd, buf, io::encodeTipDatagram(s, buf), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
      std::this_thread::sleep_for(std::chrono::microseconds(16667));
    }
    ::close(fd);
  });
  const rt::TipReferenceFn ref = [](double t, TipReference& r) {
    r.x = Vec2(0.09 + 0.005 * std::sin(t), 0.08);
    r.dx = Vec2(0.005 * std::cos(t), 0.0);
    r.ddx = Vec2(-0.005 * std::sin(t), 0.0);
  };
  const long n = softgrip::test::heapAllocationsDuring([&] { loop.run(ctrl, ref, seconds, stop); });
  sending = false;
  tracker.join();
  *out = loop.summary();
  return n;
}

TEST(RigLoop, FingertipRunAllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  const long short_run = runTipAndCountAllocations(0.1, &a);
  const long long_run = runTipAndCountAllocations(1.2, &b);
  EXPECT_EQ(a.fault, rt::Fault::None) << a.fault_message;
  EXPECT_EQ(b.fault, rt::Fault::None) << b.fault_message;
  EXPECT_GT(b.periods, a.periods + 150);
  EXPECT_GT(b.tip.accepted, a.tip.accepted + 10);  // the tips did arrive and were read
  EXPECT_EQ(long_run, short_run) << "the fingertip loop allocates per period";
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
  // the handshake ran inside the 150 ms, so fewer periods than that; the loop's deadlines
  // (run or skipped: host steal can take most of the CPU) cover what was left of it
  EXPECT_GT(loop.summary().periods + loop.summary().periods_skipped, 50);
  EXPECT_LT(loop.summary().periods, 160);
}

// ---- The two-finger gripper on one board (four segments) ----

namespace {
/// A gripper controller of the test only: commands a fixed pressure per segment.
class FixedGripperController : public GripperControllerT {
 public:
  explicit FixedGripperController(const Vec<4>& u) : u_(u) {}
  void reset(const MeasurementT<4>&) override {}
  const Vec<4>& step(double, const MeasurementT<4>& m, const GripperReference&) override {
    last_q = m.q;
    return u_;
  }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "fixed-gripper"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 4; }
  Vec<4> u_, last_q = Vec<4>::Zero();

 private:
  SignalSet signals_;
};

rt::RigLoopConfig gripperLoopConfig() {
  rt::RigLoopConfig c = testLoopConfig();
  for (int i = 0; i < 4; ++i) c.segment[i] = testSegment(i);
  return c;
}

void gripperReference(double t, GripperReference& r) {
  r.xL = Vec2(0.01 + 0.01 * std::sin(3 * t), 0.081 - 0.017 * std::sin(3 * t));
  r.dxL = Vec2(0.03 * std::cos(3 * t), -0.051 * std::cos(3 * t));
  r.ddxL = Vec2(-0.09 * std::sin(3 * t), 0.153 * std::sin(3 * t));
  r.xE = Vec2(0.02, 0.0);
  r.dxE.setZero();
  r.ddxE.setZero();
}

long runGripperAndCountAllocations(double seconds, rt::RunSummary* out) {
  PtyPair pty;
  BoardThread board(pty.master, {}, 4);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  FixedGripperController ctrl(Vec<4>(0.2, 0.4, 0.6, 0.8));
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(link, gripperLoopConfig(), log);
  std::atomic<bool> stop{false};
  const rt::GripperReferenceFn ref = gripperReference;
  const long n = softgrip::test::heapAllocationsDuring([&] { loop.run(ctrl, ref, seconds, stop); });
  if (out != nullptr) *out = loop.summary();
  return n;
}
}  // namespace

TEST(RigLoopGripper, AllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  const long short_run = runGripperAndCountAllocations(0.1, &a);
  const long long_run = runGripperAndCountAllocations(1.2, &b);
  EXPECT_EQ(a.fault, rt::Fault::None) << a.fault_message;
  EXPECT_EQ(b.fault, rt::Fault::None) << b.fault_message;
  EXPECT_GT(b.periods, a.periods + 150);
  EXPECT_EQ(long_run, short_run) << "the gripper loop allocates per period";
}

TEST(RigLoopGripper, NaNOnFinger2FlexFromTheBoardVentsBothFingers) {
  // the board emulator's NaN on flex channel 2 (finger 2 segment 1), over the real pty
  PtyPair pty;
  io::FaultInjection fi;
  fi.nan_at_s = 0.1;
  fi.nan_channel = 2;
  BoardThread board(pty.master, fi, 4);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  FixedGripperController ctrl(Vec<4>(0.2, 0.4, 0.6, 0.8));
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(link, gripperLoopConfig(), log);
  std::atomic<bool> stop{false};
  try {
    loop.run(ctrl, gripperReference, 2.0, stop);
    FAIL() << "no SensorFault";
  } catch (const io::SensorFault& e) {
    EXPECT_NE(std::string(e.what()).find("finger 2 segment 1 flex reading"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(loop.summary().vent_sent);
  EXPECT_TRUE(loop.summary().vent_confirmed);  // the board reported kValvesVented
  EXPECT_GT(board.events().vent_received_ns, 0);
  // before the fault finger 2 was pressurised like finger 1; the board's vent emptied all four
  // (LagPlant::vent zeroes every segment it has; the ramp to 0.8 bar took 40 ms of the 100)
  for (int i = 0; i < 4; ++i) EXPECT_EQ(board.plant().pressure(i), 0.0) << "segment " << i + 1;
  EXPECT_GT(ctrl.last_q[3], 0.5 * 0.8 * 0.5) << "finger 2 never moved: its channels were not commanded";
}
