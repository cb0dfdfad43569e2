// RigLoop against the board emulator over a real pty: runs at rate on the 1 ms grid, vents on
// every way out, detects each fault with its typed error, and does not allocate per period.
// Every check holds on any host, however loaded or stalled: runs last a number of
// control steps, not a wall time; faults end runs of no fixed duration; what the board
// received is read once it has received it. Timeliness (latency, jitter, the watchdog's vent
// delay on a real clock) is a benchmark's subject: bench/bench_rig_loop.cpp,
// docs/benchmarks.md. The exact timing bounds are checked on the stepped clock
// (test_rig_loop_scripted.cpp), the loop's system calls per period by test_rt_discipline.cpp.
#include <pthread.h>
#include <sched.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "../heap_allocations.hpp"
#include "record_csv.hpp"
#include "rig_loop_fixture.hpp"
#include "softgrip/control/cartesian_adaptive_controller.hpp"

using namespace softgrip;
using namespace softgrip::testing;

// Allocations of the calling thread only, malloc included (heap_allocations.hpp; the board
// thread allocates nothing either, but gtest's own threads are none of our business).

static long runAndCountAllocations(long steps, rt::RunSummary* out, long* stepped) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  // a controller with signals: copying them into each row must not allocate either
  SignalController ctrl(0.5);
  rt::LogWriter log("", ctrl.signals().names());
  rt::RigLoop loop(link, testLoopConfig(), log);
  std::atomic<bool> stop{false};
  const rt::ReferenceFn ref = stopAfterSteps(zeroReference, steps, stop);
  const long n = softgrip::test::heapAllocationsDuring([&] { loop.run(ctrl, ref, -1, stop); });
  *out = loop.summary();
  *stepped = ctrl.steps;
  return n;
}

using softgrip::test::csvFields;
using softgrip::test::readRecordCsv;

struct RateRows {
  long rows = 0, gaps = 0, first_k = -1, last_k = -1;
  bool last_overrun = false;
};

// Reads the log's rows, checking on each: its deadline (t - latency) lies on the 1 ms grid
// from the start, deadlines are skipped only after an overrun, and the overrun flag says
// whether the period ran past its deadline.
static RateRows readRateRows(const std::string& path, const rt::LogWriter& log) {
  RateRows r;
  const test::RecordCsv rec = readRecordCsv(path);
  EXPECT_EQ(rec.header() + "\n", log.header().substr(log.header().rfind('\n', log.header().size() - 2) + 1));
  long prev_k = -1;
  for (const std::vector<double>& v : rec.rows) {
    EXPECT_EQ(v.size(), rec.names.size());
    if (v.size() != rec.names.size()) break;
    const double t_us = v[rec.col("t")] * 1e6, latency = v[rec.col("latency_us")], exec = v[rec.col("exec_us")];
    const bool overrun = v[rec.col("overrun")] == 1.0;
    const double deadline = t_us - latency;  // [us] from the start
    const long k = std::lround(deadline / 1000.0);
    EXPECT_NEAR(deadline, 1000.0 * k, 2.0) << "row " << r.rows << " off the 1 ms grid";
    if (prev_k >= 0) {
      EXPECT_GT(k, prev_k) << "row " << r.rows;
      if (k - prev_k > 1) EXPECT_TRUE(r.last_overrun) << "deadlines skipped after a period on time, row " << r.rows;
      r.gaps += k - prev_k - 1;
    } else {
      r.first_k = k;
    }
    if (std::abs(latency + exec - 1000.0) > 1.0)
      EXPECT_EQ(overrun, latency + exec > 1000.0) << "overrun flag, row " << r.rows;
    prev_k = k, r.last_overrun = overrun;
    ++r.rows;
  }
  r.last_k = prev_k;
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

// The rate, read from the log's host times (not from the loop's counters), checked exactly in
// one run of 300 control steps, whatever the host's load (a stall only adds skips):
// - the deadlines of the rows (t - latency) lie on the 1 ms grid;
// - the grid points missing between rows are exactly the periods skipped, and the rows with
//   the missing points cover the grid up to the last row: periods run + points missing;
// - a skip comes only after a row flagged as an overrun, one that ran past its period (the
//   flag: latency + exec > 1 ms).
// The controller's one slow step (3.5 ms) makes every run skip at least 3 deadlines. A loop
// at half rate and one that does not count its skips fail. How late the loop wakes and how
// long it works (medians, tails) are benchmark numbers (bench/bench_rig_loop.cpp).
TEST(RigLoop, RunsAtRateTracksTheBoardAndVentsAtTheEnd) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  const std::string path = ::testing::TempDir() + "rig_loop_log.csv";
  rt::LogWriter log(path);
  rt::RigLoop loop(link, testLoopConfig(), log);
  SlowOnceController ctrl(1.0);
  std::atomic<bool> stop{false};
  loop.run(ctrl, stopAfterSteps(zeroReference, 300, stop), -1, stop);
  const rt::RunSummary& s = loop.summary();
  EXPECT_EQ(s.fault, rt::Fault::None) << s.fault_message;
  EXPECT_EQ(ctrl.steps, 300);
  EXPECT_EQ(ctrl.resets, 1);
  EXPECT_TRUE(s.vent_sent);
  EXPECT_EQ(s.frames_rejected, 0u);
  // the plant reached ~1 bar through its 20 ms lag (rate limit 20 bar/s: 50 ms ramp; 300 board
  // frames are 300 ms of the board's time), and the loop saw it: q = 0.5 rad/bar * p within
  // calibration resolution
  EXPECT_NEAR(ctrl.last_q[0], 0.5, 0.01);
  ASSERT_TRUE(board.ventedAndStopped());
  EXPECT_EQ(board.plant().pressure(0), 0.0);  // vented
  const RateRows r = readRateRows(path, log);
  EXPECT_EQ(r.rows, static_cast<long>(s.log_rows));
  EXPECT_EQ(s.log_dropped, 0u);
  EXPECT_GE(r.rows, 300);  // one row per period after the first frame; a step in each fresh one
  // skipped = the grid points missing between rows, plus those an overrun of the last row
  // jumped past the end
  EXPECT_LE(r.gaps, s.periods_skipped);
  if (!r.last_overrun) EXPECT_EQ(r.gaps, s.periods_skipped);
  EXPECT_GE(r.gaps, 3);  // the slow step's own (more after host stalls)
  // the periods before the first frame log no row, and skip nothing
  EXPECT_EQ(r.last_k + 1, s.periods + r.gaps);
  EXPECT_EQ(r.first_k, s.periods - r.rows);
  std::printf("%ld rows, %lld periods, %lld skipped, %lld overruns\n", r.rows, static_cast<long long>(s.periods),
              static_cast<long long>(s.periods_skipped), static_cast<long long>(s.overruns));
}

TEST(LogWriter, HeaderHasOneSanitisedColumnPerControllerSignal) {
  const rt::LogWriter log("", {"s_1", "V_hat", "t seen [s]", ""});
  const std::vector<std::string>& cols = log.columnNames();
  ASSERT_EQ(cols.size(), 20u + 4u);
  EXPECT_EQ(cols[19], "seq");  // the fixed columns first
  EXPECT_EQ(cols[20], "ctrl_s_1");
  EXPECT_EQ(cols[21], "ctrl_V_hat");
  EXPECT_EQ(cols[22], "ctrl_t_seen__s_");
  EXPECT_EQ(cols[23], "ctrl_signal_4");
  EXPECT_EQ(log.signalCount(), 4);
  // the whole header of a joint-space rig log, written out (docs/conventions.md section 5)
  EXPECT_EQ(rt::LogWriter("").header(),
            "# softgrip record 1\n# fingers = 1\n# segments = 2\n# space = joint\n# groups = rig_timing\n"
            "# settings = {}\n# units = s,rad,rad,bar,bar,bar,bar,rad,rad,rad/s,rad/s,rad/s^2,rad/s^2,1,us,us,us,1,us,1\n"
            "t,q_1,q_2,p_1,p_2,p_cmd_1,p_cmd_2,qd_1,qd_2,dqd_1,dqd_2,ddqd_1,ddqd_2,fault,latency_us,exec_us,"
            "frame_age_us,overrun,board_time_us,seq\n");
}

TEST(LogWriter, HeaderCarriesTheRunsSettingsAsJson) {
  const rt::LogWriter log("", rt::rigLayout(rt::LogSpace::Joint, {}), {{"controller", "pid"}, {"note", "a \"b\"\n"}});
  EXPECT_NE(log.header().find("# settings = {\"controller\": \"pid\", \"note\": \"a \\\"b\\\"\\u000a\"}\n"),
            std::string::npos)
      << log.header();
}

TEST(LogWriter, RowsReadBackBitForBit) {
  const std::string path = ::testing::TempDir() + "log_writer_values.csv";
  std::vector<rt::LogRow> pushed(3);
  {
    rt::LogWriter log(path, {"x"});
    for (int k = 0; k < 3; ++k) {
      rt::LogRow& r = pushed[std::size_t(k)];
      r.t = 0.1 * k + 1.0 / 3.0;
      for (int i = 0; i < 2; ++i) r.q[i] = std::sqrt(2.0) * (k + i + 1), r.p[i] = 1.1 * i + k, r.p_cmd[i] = 0.7 / (i + 1);
      for (int j = 0; j < 6; ++j) r.reference[j] = std::exp(-j - k);
      r.fault = k, r.latency_us = 12.5, r.seq = std::uint16_t(65535 - k), r.board_time_us = 4000000000u, r.overrun = 1;
      r.signal[0] = 1e-300 * (k + 1);
      ASSERT_TRUE(log.push(r));
    }
  }
  const test::RecordCsv rec = readRecordCsv(path);
  ASSERT_EQ(rec.rows.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const rt::LogRow& r = pushed[k];
    EXPECT_EQ(rec.value(k, "t"), r.t);
    EXPECT_EQ(rec.value(k, "q_2"), r.q[1]);
    EXPECT_EQ(rec.value(k, "p_1"), r.p[0]);
    EXPECT_EQ(rec.value(k, "p_cmd_2"), r.p_cmd[1]);
    EXPECT_EQ(rec.value(k, "qd_1"), r.reference[0]);
    EXPECT_EQ(rec.value(k, "dqd_2"), r.reference[3]);
    EXPECT_EQ(rec.value(k, "ddqd_2"), r.reference[5]);
    EXPECT_EQ(rec.value(k, "fault"), r.fault);
    EXPECT_EQ(rec.value(k, "seq"), r.seq);
    EXPECT_EQ(rec.value(k, "board_time_us"), 4000000000.0);
    EXPECT_EQ(rec.value(k, "ctrl_x"), r.signal[0]);
  }
}

namespace {
// Keeps what the log thread hands a sink, and the thread's scheduling policy when it does.
struct CapturingSink : rt::RowSink {
  std::vector<std::uint64_t> index;
  std::vector<std::vector<double>> rows;
  int policy = -1;
  long flushes = 0;
  void row(std::uint64_t i, const double* v, std::size_t n) override {
    index.push_back(i);
    rows.emplace_back(v, v + n);
    policy = sched_getscheduler(0);
  }
  void flush() override { ++flushes; }
};
}  // namespace

TEST(LogWriter, AnAttachedSinkGetsEveryRowOfTheFileWithItsLineIndex) {
  const std::string path = ::testing::TempDir() + "log_writer_sink.csv";
  CapturingSink sink;
  {
    rt::LogWriter log(path, {"x"});
    log.attach(&sink);
    for (int k = 0; k < 50; ++k) {
      rt::LogRow r;
      r.t = 0.001 * k;
      r.q[0] = std::sqrt(2.0) * k, r.p_cmd[1] = 1.0 / (k + 1), r.signal[0] = -1e-300 * k;
      ASSERT_TRUE(log.push(r));
    }
  }  // (the destructor drains and joins)
  const test::RecordCsv rec = readRecordCsv(path);
  ASSERT_EQ(rec.rows.size(), 50u);
  ASSERT_EQ(sink.rows.size(), 50u);
  EXPECT_GE(sink.flushes, 1);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(sink.index[k], k);
    ASSERT_EQ(sink.rows[k].size(), rec.names.size());
    for (std::size_t j = 0; j < rec.names.size(); ++j) EXPECT_EQ(sink.rows[k][j], rec.value(k, rec.names[j])) << k << " " << j;
  }
}

TEST(LogWriter, TheLogThreadRunsAtNormalPriorityUnderAFifoControlThread) {
  CapturingSink sink;
  bool fifo = false;
  std::thread control([&] {  // a control thread as softgrip-rig's: SCHED_FIFO before it opens the log
    sched_param sp{};
    sp.sched_priority = 10;
    fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0;
    if (!fifo) return;
    rt::LogWriter log("");
    log.attach(&sink);
    rt::LogRow r;
    log.push(r);
    log.close();
  });
  control.join();
  if (!fifo) GTEST_SKIP() << "SCHED_FIFO refused here (no CAP_SYS_NICE / RLIMIT_RTPRIO): nothing to inherit";
  ASSERT_EQ(sink.rows.size(), 1u);
  EXPECT_EQ(sink.policy, SCHED_OTHER) << "the log thread inherited the control thread's SCHED_FIFO";
}

TEST(RigLoop, RefusesALogOpenedForAnotherSegmentCountBeforeSendingAnything) {
  PtyPair pty;
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  record::Layout three = rt::rigLayout(rt::LogSpace::Joint, {});
  three.segments = 3;  // a joint log of 3 segments would label a 2-segment run's columns wrongly
  rt::LogWriter log("", three);
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(1.0);
  std::atomic<bool> stop{false};
  try {
    loop.run(ctrl, zeroReference, 0.01, stop);
    FAIL() << "a 3-segment log accepted for a 2-segment controller";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1 x 3 segments"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ctrl.resets, 0);
}

// Every K x n a row carries, joint and tip_sample: each per-segment value lands in the column the
// convention names for it (finger-major: row index (k - 1) n + i - 1 is q_f<k>_s<i>), each
// per-finger one in <base>_f<k>, read back from the file by name.
TEST(LogWriter, PerSegmentAndPerFingerValuesLandInTheirNamedColumns) {
  for (int K = 1; K <= 2; ++K)
    for (int n = 1; n <= 8; ++n) {
      record::Layout l = rt::rigLayout(rt::LogSpace::Joint, {"a"});
      l.fingers = K, l.segments = n, l.groups |= record::kTipSample;
      const std::string path = ::testing::TempDir() + "log_writer_layout.csv";
      rt::LogRow r;
      r.t = 0.5;
      for (int j = 0; j < K * n; ++j) r.q[j] = 1 + j, r.p[j] = 100 + j, r.p_cmd[j] = 200 + j;
      for (int j = 0; j < 3 * K * n; ++j) r.reference[j] = 300 + j;
      for (int k = 0; k < K; ++k) r.tip_x[k] = 400 + k, r.tip_seq[k] = 500u + unsigned(k);
      r.signal[0] = -1;
      {
        rt::LogWriter log(path, l);
        ASSERT_TRUE(log.push(r));
      }
      const test::RecordCsv rec = readRecordCsv(path);
      ASSERT_EQ(rec.rows.size(), 1u);
      ASSERT_EQ(rec.names.size(), rec.rows[0].size());
      auto seg = [K](const std::string& base, int k, int i) {
        return K == 1 ? base + "_" + std::to_string(i) : base + "_f" + std::to_string(k) + "_s" + std::to_string(i);
      };
      for (int k = 1; k <= K; ++k) {
        for (int i = 1; i <= n; ++i) {
          const int j = (k - 1) * n + i - 1;
          EXPECT_EQ(rec.value(0, seg("q", k, i)), 1 + j) << K << "x" << n;
          EXPECT_EQ(rec.value(0, seg("p", k, i)), 100 + j) << K << "x" << n;
          EXPECT_EQ(rec.value(0, seg("p_cmd", k, i)), 200 + j) << K << "x" << n;
          EXPECT_EQ(rec.value(0, seg("qd", k, i)), 300 + j) << K << "x" << n;
          EXPECT_EQ(rec.value(0, seg("ddqd", k, i)), 300 + 2 * K * n + j) << K << "x" << n;
        }
        const std::string f = K == 1 ? "" : "_f" + std::to_string(k);
        EXPECT_EQ(rec.value(0, "tip_x" + f), 400 + k - 1) << K << "x" << n;
        EXPECT_EQ(rec.value(0, "tip_seq" + f), 500 + k - 1) << K << "x" << n;
      }
      EXPECT_EQ(rec.value(0, "ctrl_a"), -1.0);
    }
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
  loop.run(ctrl, stopAfterSteps(zeroReference, 100, stop), -1, stop);
  ASSERT_EQ(loop.summary().fault, rt::Fault::None);
  const test::RecordCsv rec = readRecordCsv(path);
  ASSERT_EQ(rec.names.size(), 24u);
  EXPECT_EQ(rec.names[20], "ctrl_q_seen_1");
  EXPECT_EQ(rec.names[21], "ctrl_q_seen_2");
  EXPECT_EQ(rec.names[22], "ctrl_steps");
  EXPECT_EQ(rec.names[23], "ctrl_t_seen__s_");
  long rows = 0;
  double prev_steps = 0, prev_seq = -1, last_steps = 0;
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    ASSERT_EQ(rec.rows[k].size(), 24u) << "row " << k;
    const double q1 = rec.value(k, "q_1"), q2 = rec.value(k, "q_2"), seq = rec.value(k, "seq");
    // the angles the controller saw are the ones logged from the measurement, bit for bit
    EXPECT_EQ(rec.value(k, "ctrl_q_seen_1"), q1) << "row " << k;
    EXPECT_EQ(rec.value(k, "ctrl_q_seen_2"), q2) << "row " << k;
    // one step per new sensor frame, none in a stale period (values held)
    const double steps = rec.value(k, "ctrl_steps");
    EXPECT_EQ(steps - prev_steps, seq != prev_seq ? 1.0 : 0.0) << "row " << rows;
    prev_steps = steps, prev_seq = seq, last_steps = steps;
    ++rows;
  }
  // a row for every period after the first frame: at least one per step
  EXPECT_EQ(rows, static_cast<long>(loop.summary().log_rows));
  EXPECT_GE(rows, 100);
  EXPECT_EQ(last_steps, 100.0);
  EXPECT_EQ(ctrl.steps, 100);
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

// A short and a long run, each of a number of control steps (not of wall time: under host
// steal 0.4 s once ran 147 periods, so a wall duration did not make the long run longer):
// the long one runs 300 more stepped periods, whatever the host's load, and allocates no more.
TEST(RigLoop, AllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  long a_steps = 0, b_steps = 0;
  const long short_run = runAndCountAllocations(100, &a, &a_steps);
  const long long_run = runAndCountAllocations(400, &b, &b_steps);
  EXPECT_EQ(a.fault, rt::Fault::None) << a.fault_message;
  EXPECT_EQ(b.fault, rt::Fault::None) << b.fault_message;
  EXPECT_EQ(b_steps - a_steps, 300);
  EXPECT_GE(b.periods, 400);
  EXPECT_EQ(long_run, short_run) << "the loop allocates per period";
}

// A fingertip run: the Cartesian adaptive controller, tips over real loopback UDP at 60 Hz
// from a thread started outside the counted region (TipTracker: one stack buffer, no
// allocation of its own). The tip watchdog's bounds are test_rig_loop_tip.cpp's subject, on
// the stepped clock; here a host stall must not end the run, so the tip may be 1 s old.
static long runTipAndCountAllocations(long steps, rt::RunSummary* out) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  CartesianAdaptiveController2 ctrl(FingerModel2::thesis());
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Tip);
  io::TipReceiver tips("127.0.0.1:0");
  TipTracker tracker(tips.port());
  rt::RigLoopConfig cfg = testLoopConfig();
  cfg.tip_max_age_s = 1.0;
  rt::RigLoop loop(link, cfg, log);
  loop.setTipSource(&tips);
  std::atomic<bool> stop{false};
  const rt::TipReferenceFn ref = stopAfterSteps(rt::TipReferenceFn(tipReference), steps, stop);
  const long n = softgrip::test::heapAllocationsDuring([&] { loop.run(ctrl, ref, -1, stop); });
  *out = loop.summary();
  return n;
}

TEST(RigLoop, FingertipRunAllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  const long short_run = runTipAndCountAllocations(100, &a);
  const long long_run = runTipAndCountAllocations(400, &b);
  EXPECT_EQ(a.fault, rt::Fault::None) << a.fault_message;
  EXPECT_EQ(b.fault, rt::Fault::None) << b.fault_message;
  // (the runs step exactly 100 and 400 times: stopAfterSteps; each step is a period)
  EXPECT_GE(a.periods, 100);
  EXPECT_GE(b.periods, 400);
  EXPECT_GT(b.tip.accepted, 0u);  // the tips did arrive and were read (the first before the run)
  EXPECT_EQ(long_run, short_run) << "the fingertip loop allocates per period";
}

// The board stops streaming 0.1 s after it started: the watchdog vents. How soon after the
// stop (the first wake-up more than watchdog_ms after the one that read the last frame, the
// Vent in that same period) is checked exactly on the stepped clock
// (RigLoopScripted.BoardThatStopsStreamingIsVentedAtTheFirstWakeUpPastTheWatchdog); the delay
// on a real clock is a benchmark number. Here what holds on any host: the run (of no fixed
// duration) ends in WatchdogTimeout, the board receives the Vent, and the fault names a
// silence of at least the watchdog (a host stall can lengthen it, never shorten it).
TEST(RigLoop, WatchdogVentsWhenTheBoardStopsStreaming) {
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
  EXPECT_THROW(loop.run(ctrl, zeroReference, -1, stop), io::WatchdogTimeout);
  EXPECT_TRUE(loop.summary().vent_sent);
  EXPECT_TRUE(board.ventedAndStopped());
  const std::string& why = loop.summary().fault_message;
  const std::size_t at = why.find("no valid sensor frame for ");
  ASSERT_NE(at, std::string::npos) << why;
  const double silent_ms = std::stod(why.substr(at + 26));
  EXPECT_GE(silent_ms, 20.0) << why;
}

namespace {
// A loop at testLoopConfig() and a constant 0.5 bar, against a board thread with these faults
// on a fresh pty.
struct FaultyBoardRun {
  explicit FaultyBoardRun(const io::FaultInjection& fi) : board(pty.master, fi) {}
  PtyPair pty;
  BoardThread board;
  io::SerialTransport link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log{""};
  rt::RigLoop loop{link, testLoopConfig(), log};
  ConstantController ctrl{0.5};
  std::atomic<bool> stop{false};
};
}  // namespace

TEST(RigLoop, OutOfRangeReadingIsASensorFaultAndVents) {
  io::FaultInjection fi;
  fi.out_of_range_at_s = 0.05;
  FaultyBoardRun r(fi);
  try {
    r.loop.run(r.ctrl, zeroReference, -1, r.stop);  // (the fault ends it)
    FAIL() << "no SensorFault";
  } catch (const io::SensorFault& e) {
    EXPECT_NE(std::string(e.what()).find("segment 1 flex reading"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(r.board.ventedAndStopped());
}

// Boards of protocol v1 (4 fixed channels), v2 (no target in the HelloAck) and v4 (newer than
// this host): each answers with its own version byte and is refused at that answer, without a
// valve command or a controller step, the message saying what to do.
TEST(RigLoop, ABoardOfAnotherVersionIsRefusedSayingWhatToDoWithoutCommanding) {
  for (int version : {1, 2, io::kProtocolVersion + 1}) {
    io::FaultInjection fi;
    fi.version = version;
    FaultyBoardRun r(fi);
    try {
      r.loop.run(r.ctrl, zeroReference, 1.0, r.stop);
      FAIL() << "a v" << version << " board was accepted";
    } catch (const io::VersionMismatch& e) {
      EXPECT_EQ(e.theirs(), version);
      const std::string v = std::to_string(version);
      const std::string advice = version < io::kProtocolVersion
                                     ? "update the board's firmware to protocol v3, or run a softgrip release that speaks v" + v
                                     : "update softgrip to a release that speaks protocol v" + v;
      EXPECT_EQ(std::string(e.what()),
                "protocol version mismatch: softgrip-rig speaks v3, the board v" + v + " (" + advice + ")");
    }
    EXPECT_EQ(r.board.events().commands, 0u);  // not a single valve command
    EXPECT_EQ(r.ctrl.steps, 0);
    EXPECT_TRUE(r.board.ventedAndStopped());
    EXPECT_EQ(r.loop.summary().board, "");  // its HelloAck was not read
  }
}

TEST(RigLoop, ASixteenChannelBoardServesAOneFingerRun) {
  PtyPair pty;
  BoardThread board(pty.master, {}, 2, 10.0, io::kMaxChannels);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  loop.run(ctrl, zeroReference, 0.2, stop);
  EXPECT_GT(loop.summary().frames_ok, 0u);
  EXPECT_GT(board.events().commands, 0u);
  EXPECT_EQ(loop.summary().fault, rt::Fault::None);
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

// The stop flag, set once the board has the loop's first command (an event: the loop is
// running), ends the run cleanly. The only time bound is one a real clock gives for free: the
// loop cannot have run or skipped more deadlines than milliseconds passed around run().
TEST(RigLoop, StopFlagEndsTheRunCleanlyAndVents) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  rt::LogWriter log("");
  rt::RigLoop loop(link, testLoopConfig(), log);
  ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    for (int i = 0; i < 30000 && board.events().first_command_ns == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    stop = true;
  });
  const std::int64_t t0 = io::monotonicNs();
  try {
    loop.run(ctrl, zeroReference, -1, stop);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
  }
  const std::int64_t elapsed_ns = io::monotonicNs() - t0;
  stopper.join();
  const rt::RunSummary& s = loop.summary();
  EXPECT_EQ(s.fault, rt::Fault::None) << s.fault_message;
  EXPECT_TRUE(s.vent_sent);
  EXPECT_TRUE(board.ventedAndStopped());
  EXPECT_GT(s.periods, 0);
  EXPECT_GT(ctrl.steps, 0);
  // (the last skip may jump one deadline past the end)
  EXPECT_LE(s.periods + s.periods_skipped, elapsed_ns / 1'000'000 + 2);
}

// ---- The two-finger gripper on one board (four segments) ----

namespace {
long runGripperAndCountAllocations(long steps, rt::RunSummary* out, long* stepped) {
  PtyPair pty;
  BoardThread board(pty.master, {}, 4);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  FixedGripperController ctrl(Vec<4>(0.2, 0.4, 0.6, 0.8));
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(link, gripperLoopConfig(), log);
  std::atomic<bool> stop{false};
  const rt::GripperReferenceFn ref = stopAfterSteps(rt::GripperReferenceFn(gripperReference), steps, stop);
  const long n = softgrip::test::heapAllocationsDuring([&] { loop.run(ctrl, ref, -1, stop); });
  *out = loop.summary();
  *stepped = ctrl.steps;
  return n;
}
}  // namespace

TEST(RigLoopGripper, AllocationsDoNotGrowWithThePeriodsRun) {
  rt::RunSummary a, b;
  long a_steps = 0, b_steps = 0;
  const long short_run = runGripperAndCountAllocations(100, &a, &a_steps);
  const long long_run = runGripperAndCountAllocations(400, &b, &b_steps);
  EXPECT_EQ(a.fault, rt::Fault::None) << a.fault_message;
  EXPECT_EQ(b.fault, rt::Fault::None) << b.fault_message;
  EXPECT_EQ(b_steps - a_steps, 300);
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
    loop.run(ctrl, gripperReference, -1, stop);  // (the fault ends it)
    FAIL() << "no SensorFault";
  } catch (const io::SensorFault& e) {
    EXPECT_NE(std::string(e.what()).find("finger 2 segment 1 flex reading"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(loop.summary().vent_sent);
  // the board got the Vent (whether its confirmation came within vent()'s 100 ms of wall time
  // is the host's business), and it emptied all four chambers (LagPlant::vent zeroes every
  // segment it has; before the fault finger 2 was pressurised like finger 1: the ramp to 0.8
  // bar took 40 ms of the 100)
  ASSERT_TRUE(board.ventedAndStopped());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(board.plant().pressure(i), 0.0) << "segment " << i + 1;
  EXPECT_GT(ctrl.last_q[3], 0.5 * 0.8 * 0.5) << "finger 2 never moved: its channels were not commanded";
}
