// Real-time loop benchmark: the timing numbers the tests do not assert. The real
// RigLoop on a pty against the board emulator in a thread of the same process (the loop test
// fixture's setup: SCHED_FIFO 80 / 70 where permitted), on CLOCK_MONOTONIC:
//   1. one run of `seconds` (default 10) at 1 kHz: wake-up latency (wake-up minus deadline)
//      and exec time (wake-up to command sent) per period, from the log's rows: median, p90,
//      p99, max; rows with either above half a period ("late"); overruns and deadlines skipped;
//   2. `reps` (default 20) runs whose board stops streaming after 0.1 s, watchdog 20 ms: the
//      delay from the board's stream stop to the Vent it receives (both board side, on the
//      same clock). On time it is the watchdog plus at most one loop period (the stepped-clock
//      test's exact 21 ms after the last frame was read), less the up to one board period
//      between the last frame and the stop; a host stall adds to it.
//   With a third argument `feed`, run 1 is made twice, without and with the live view's feed
//   (rt::RecordPublisher on the log thread, to a UDP socket drained here), and the ratios printed.
// Run: build/bench/bench_rig_loop [seconds] [reps] [feed]   (see docs/benchmarks.md)
#include <netinet/in.h>
#include <pty.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "softgrip/io/board_emulator.hpp"
#include "softgrip/io/serial_transport.hpp"
#include "softgrip/rt/log_writer.hpp"
#include "softgrip/rt/realtime.hpp"
#include "softgrip/rt/record_publisher.hpp"
#include "softgrip/rt/rig_loop.hpp"
#include "rt/loop_fixture.hpp"  // the loop tests' board on a pty (tests/cpp)
#include "rt/record_csv.hpp"    // and their record reader

using namespace softgrip;

namespace {

using testing::BoardThread;
using testing::PtyPair;

rt::RigLoopConfig loopConfig(double watchdog_s) {
  rt::RigLoopConfig c = testing::testLoopConfig();
  c.watchdog_s = watchdog_s;
  return c;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

void printStats(const char* what, const std::vector<double>& v, const char* unit) {
  std::printf("%-34s median %8.1f  p90 %8.1f  p99 %8.1f  max %9.1f %s  (n = %zu)\n", what, quantile(v, 0.5),
              quantile(v, 0.9), quantile(v, 0.99), v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()), unit,
              v.size());
}

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

struct PeriodStats {
  std::vector<double> latency, exec;
};

// A UDP socket on 127.0.0.1 drained by a thread: the view's end of the feed.
class FeedSink {
 public:
  FeedSink() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    socklen_t len = sizeof(a);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    timeval tv{0, 50000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    thread_ = std::thread([this] {
      char buf[65536];
      while (!stop_) received_ += ::recv(fd_, buf, sizeof(buf), 0) > 0;
    });
  }
  ~FeedSink() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  int port() const { return port_; }
  long received() const { return received_; }

 private:
  int fd_ = -1, port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<long> received_{0};
  std::thread thread_;
};

// One run of `seconds`; with `feed`, the log's rows also go to a RecordPublisher (docs/views.md).
PeriodStats periodRun(double seconds, bool feed) {
  PtyPair pty;
  BoardThread board(pty.master, {}, 2, seconds + 60.0);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  const std::string path = "/tmp/bench_rig_loop_" + std::to_string(getpid()) + ".csv";
  rt::LogWriter log(path);
  FeedSink sink;
  std::unique_ptr<rt::RecordPublisher> pub;
  if (feed) {
    pub = std::make_unique<rt::RecordPublisher>("127.0.0.1:" + std::to_string(sink.port()), log.header(),
                                                log.columnNames().size());
    log.attach(pub.get());
  }
  rt::RigLoop loop(link, loopConfig(0.2), log);
  testing::ConstantController ctrl(0.5);
  std::atomic<bool> stop{false};
  loop.run(ctrl, testing::zeroReference, seconds, stop);
  const rt::RunSummary& s = loop.summary();
  PeriodStats st;
  long late = 0;
  const test::RecordCsv rec = test::readRecordCsv(path);  // the record, by column name
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    st.latency.push_back(rec.value(k, "latency_us"));
    st.exec.push_back(rec.value(k, "exec_us"));
    late += st.latency.back() > 500.0 || st.exec.back() > 500.0;
  }
  std::remove(path.c_str());
  std::printf("-- view feed %s\n", feed ? "ON" : "off");
  printStats("wake-up latency", st.latency, "us");
  printStats("exec (wake-up to command sent)", st.exec, "us");
  std::printf("periods run %lld, overruns %lld, deadlines skipped %lld, late rows (> 500 us) %ld (%.2f %%), "
              "fault %s\n",
              static_cast<long long>(s.periods), static_cast<long long>(s.overruns),
              static_cast<long long>(s.periods_skipped), late,
              st.latency.empty() ? 0.0 : 100.0 * static_cast<double>(late) / static_cast<double>(st.latency.size()),
              rt::faultName(s.fault));
  if (pub)
    std::printf("feed: %llu rows sent in %llu datagrams, %llu dropped; %ld datagrams received\n",
                static_cast<unsigned long long>(pub->rowsSent()), static_cast<unsigned long long>(pub->datagramsSent()),
                static_cast<unsigned long long>(pub->rowsDropped()), sink.received());
  return st;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20;
  const rt::RealtimeResult rts = rt::setupRealtime(rt::RealtimeMode::Try, 80, -1, 0, false);
  std::printf("bench_rig_loop: %.1f s at 1 kHz, %d watchdog runs; load average %s; %s\n", seconds, reps,
              loadAverage().c_str(), rts.fifo ? "SCHED_FIFO 80 (board 70)" : "SCHED_OTHER (no real-time priority)");

  // 1. latency and exec time per period; with "feed", without and with the view's feed
  const bool compare = argc > 3 && std::string(argv[3]) == "feed";
  const PeriodStats off = periodRun(seconds, false);
  if (compare) {
    const PeriodStats on = periodRun(seconds, true);
    std::printf("the view feed's cost (on / off): latency median %.2f, p99 %.2f; exec median %.2f, p99 %.2f\n",
                quantile(on.latency, 0.5) / quantile(off.latency, 0.5),
                quantile(on.latency, 0.99) / quantile(off.latency, 0.99),
                quantile(on.exec, 0.5) / quantile(off.exec, 0.5), quantile(on.exec, 0.99) / quantile(off.exec, 0.99));
  }

  // 2. the watchdog's vent after the board stops streaming
  std::vector<double> delay;
  int early = 0;
  for (int k = 0; k < reps; ++k) {
    io::FaultInjection fi;
    fi.stop_after_s = 0.1;
    PtyPair pty;
    BoardThread board(pty.master, fi, 2, 60.0);
    auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
    rt::LogWriter log("");
    rt::RigLoop loop(link, loopConfig(0.020), log);
    testing::ConstantController ctrl(0.5);
    std::atomic<bool> stop{false};
    try {
      loop.run(ctrl, testing::zeroReference, -1, stop);
    } catch (const io::WatchdogTimeout&) {
    }
    for (int i = 0; i < 5000 && board.events().vent_received_ns == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const io::BoardEvents& ev = board.events();
    if (ev.streaming_stopped_ns == 0 || ev.vent_received_ns <= ev.streaming_stopped_ns) {
      ++early;  // a host stall longer than the watchdog before the stop
      continue;
    }
    delay.push_back((ev.vent_received_ns - ev.streaming_stopped_ns) / 1e6);
  }
  printStats("vent after stream stop (wd 20 ms)", delay, "ms");
  std::printf("watchdog fired before the stop (host stall > 20 ms): %d of %d runs\n", early, reps);
  std::printf("load average at the end %s\n", loadAverage().c_str());
  return 0;
}
