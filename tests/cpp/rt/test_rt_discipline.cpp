// The real-time thread's discipline, checked deterministically: the real RigLoop on
// a real pty against the board emulator, on the real steady clock, with the syscall counter
// (syscall_counter.hpp, seccomp) on the loop's thread and the heap-allocation counter
// (heap_allocations.hpp) on the same thread. Per period the loop may make only
//   - the sleep to its deadline: clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME), one;
//   - the link's read: a zero-timeout poll(2) of the pty, each answered POLLIN followed by one
//     read(2), until a poll finds nothing or a read EAGAIN (SerialTransport::fill);
//   - the link's write: one write(2) of the valve command to the pty in every period after
//     the first sensor frame (plus, only if the pty's buffer is full, SerialTransport::sendRaw's
//     wait for room: a poll(2) with a timeout between two writes);
//   - a fingertip run's tip stream: recv(2) (recvfrom) with MSG_DONTWAIT, once per pending
//     datagram and once more (EAGAIN);
//   - clock_gettime, should the vDSO fall back to a system call;
// and allocates nothing. Anything else - a futex (a lock that waited, a condition variable),
// getrusage, a relative sleep (usleep, sleep_for), sched_yield, mmap, openat, an extra write
// - fails the test, naming the call and how many periods made it.
//
// The verdict is read off the counts and the loop's own summary, never off wall time: the
// trace is split into periods at the loop's sleeps (the first sleep opens the loop, calls
// before it are the handshake; the last opens the final period, whose calls mix with the
// vent's), every complete period is checked against the rules above, and the totals against
// the summary (sleeps == periods run, command writes == log rows, tip reads == datagrams
// received + periods; after the last sleep: the final command and the vent's 6 frames). Runs
// last a number of control steps (stopAfterSteps), not a wall time, and a short and a long
// run are compared: the long one's extra periods add exactly their sleeps and no heap
// allocation. The handshake's and the vent's calls (polls with a timeout, the log writer's
// join: futex, a new thread's first malloc arena: mmap) are printed, not judged. Host load
// only changes how many periods are stale or skipped, which the rules account for.
//
// Measured here (2 cores, with and without two `yes` beside it): per period exactly 1
// clock_nanosleep, 1 write, 1.00 read, 2.00 zero-timeout polls (fingertip: + 1.06 recvfrom at
// 60 Hz tips), no clock_gettime (the vDSO answers it), nothing else.
//
// Not caught: an uncontended lock (two atomics, no call: it costs nothing until contended,
// and then its futex is caught), work that makes no call (a spin; that is a benchmark's
// subject, docs/benchmarks.md), and a call the vDSO answers in user space.
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <sys/syscall.h>
#include <time.h>

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "../heap_allocations.hpp"
#include "../syscall_counter.hpp"
#include "rig_loop_fixture.hpp"
#include "softgrip/control/cartesian_adaptive_controller.hpp"
#include "softgrip/rt/record_publisher.hpp"

using namespace softgrip;
using namespace softgrip::testing;
using softgrip::test::Syscall;
using softgrip::test::syscallName;
using softgrip::test::SyscallTrace;

namespace {

bool isLoopSleep(const Syscall& c) {
  return c.nr == SYS_clock_nanosleep && c.args[0] == static_cast<std::uint64_t>(CLOCK_MONOTONIC) &&
         c.args[1] == static_cast<std::uint64_t>(TIMER_ABSTIME);
}

#ifdef SYS_poll
constexpr int kPoll = SYS_poll;
// poll(fds, 1, 0): the link's readiness check; poll(fds, 1, t > 0): a wait
bool isZeroPoll(const Syscall& c) { return c.nr == kPoll && c.args[1] == 1 && c.args[2] == 0; }
#else
constexpr int kPoll = SYS_ppoll;  // (the timeout is behind a pointer: every ppoll counts as the check)
bool isZeroPoll(const Syscall& c) { return c.nr == kPoll && c.args[1] == 1; }
#endif

/// The loop thread's calls, period by period (see the file's comment).
struct Profile {
  long loop_sleeps = 0;    ///< clock_nanosleep(MONOTONIC, ABSTIME) in the whole run
  long periods = 0;        ///< complete periods: from one loop sleep to the next
  long commanded = 0;      ///< of those, periods that wrote the valve command
  long reads = 0, zero_polls = 0, writes = 0, write_waits = 0, tip_recvs = 0, clock_gettimes = 0;
  long max_reads = 0;      ///< the most link reads in one period
  std::map<std::string, long> disallowed;  ///< calls outside the allowed set, in complete periods
  std::map<int, long> setup, teardown;  ///< all calls before the first / after the last loop sleep
  long setup_writes = 0, teardown_writes = 0, teardown_write_waits = 0, total_tip_recvs = 0;
  std::vector<std::string> broken;  ///< per-period rule violations (the first few)
};

template <class Key>
std::string names(const std::map<Key, long>& m, long periods = 0) {
  std::ostringstream s;
  for (const auto& [key, n] : m) {
    if constexpr (std::is_same_v<Key, int>)
      s << (s.tellp() > 0 ? ", " : "") << syscallName(key) << " " << n;
    else
      s << (s.tellp() > 0 ? ", " : "") << key << " " << n;
    if (periods > 0) s << " (" << double(n) / double(periods) << " per period)";
  }
  return s.tellp() > 0 ? s.str() : "none";
}

// A call outside the allowed set, named with what tells it from an allowed one.
std::string disallowedName(const Syscall& c, int link_fd) {
  const std::string name = syscallName(c.nr);
  if (c.nr == SYS_clock_nanosleep)
    return name + " (clock " + std::to_string(c.args[0]) + ", flags " + std::to_string(c.args[1]) +
           ": not the sleep to the deadline)";
  if (c.nr == kPoll) return name + " (a wait, timeout " + std::to_string(static_cast<int>(c.args[2])) + " ms)";
  if ((c.nr == SYS_write || c.nr == SYS_read) && c.args[0] != std::uint64_t(link_fd))
    return name + " (fd " + std::to_string(c.args[0]) + ", not the link's " + std::to_string(link_fd) + ")";
  return name;
}

Profile profile(const SyscallTrace& t, int link_fd, bool tip) {
  Profile p;
  std::vector<std::size_t> sleeps;
  for (std::size_t i = 0; i < t.calls.size(); ++i)
    if (isLoopSleep(t.calls[i])) sleeps.push_back(i);
  p.loop_sleeps = static_cast<long>(sleeps.size());
  const auto isLinkWrite = [&](const Syscall& c) { return c.nr == SYS_write && c.args[0] == std::uint64_t(link_fd); };
  const auto isTipRecv = [](const Syscall& c) { return c.nr == SYS_recvfrom && (c.args[3] & MSG_DONTWAIT); };
  // sendRaw waiting for room in a full pty: a poll with a timeout between two link writes
  const auto isWriteWait = [&](std::size_t i) {
    return t.calls[i].nr == kPoll && !isZeroPoll(t.calls[i]) && i > 0 && i + 1 < t.calls.size() &&
           isLinkWrite(t.calls[i - 1]) && isLinkWrite(t.calls[i + 1]);
  };
  for (const Syscall& c : t.calls) p.total_tip_recvs += isTipRecv(c);
  if (sleeps.empty()) {
    for (const Syscall& c : t.calls) ++p.setup[c.nr];
    return p;
  }
  for (std::size_t i = 0; i < sleeps.front(); ++i) {
    ++p.setup[t.calls[i].nr];
    p.setup_writes += isLinkWrite(t.calls[i]);
  }
  for (std::size_t i = sleeps.back() + 1; i < t.calls.size(); ++i) {
    const Syscall& c = t.calls[i];
    ++p.teardown[c.nr];
    p.teardown_writes += isLinkWrite(c);
    p.teardown_write_waits += isWriteWait(i);
  }
  auto broke = [&](long k, const std::string& why) {
    if (p.broken.size() < 5) p.broken.push_back("period " + std::to_string(k + 1) + ": " + why);
  };
  bool commanding = false;
  for (std::size_t k = 0; k + 1 < sleeps.size(); ++k) {
    long r = 0, z = 0, w = 0, waits = 0, recvs = 0;
    for (std::size_t i = sleeps[k] + 1; i < sleeps[k + 1]; ++i) {
      const Syscall& c = t.calls[i];
      if (c.nr == SYS_read && c.args[0] == std::uint64_t(link_fd)) {
        ++r;
      } else if (isZeroPoll(c)) {
        ++z;
      } else if (isLinkWrite(c)) {
        ++w;
      } else if (isWriteWait(i)) {
        ++waits;  // (bounded: sendRaw gives up after 2 ms)
      } else if (isTipRecv(c)) {
        ++recvs;
      } else if (c.nr == SYS_clock_gettime) {
        ++p.clock_gettimes;
      } else {
        ++p.disallowed[disallowedName(c, link_fd)];
      }
    }
    ++p.periods;
    p.reads += r, p.zero_polls += z, p.writes += w, p.write_waits += waits, p.tip_recvs += recvs;
    p.max_reads = std::max(p.max_reads, r);
    // the link's read: every read follows a poll that found data; the last poll found none
    // (or the last read found nothing: EAGAIN)
    if (z - r != 0 && z - r != 1) broke(k, std::to_string(z) + " zero-timeout polls for " + std::to_string(r) + " reads");
    // one command per period once the first sensor frame is in (each wait for room in the
    // pty buffer is followed by one more write)
    const long commands = w - waits;
    if (commands != 0 && commands != 1) broke(k, std::to_string(w) + " link writes (" + std::to_string(waits) + " waits)");
    if (commands == 0 && commanding) broke(k, "no command after the first one");
    if (commands == 1) commanding = true, ++p.commanded;
    if (tip && commands == 1 && recvs < 1) broke(k, "the tip stream not read");
  }
  return p;
}

struct DisciplineRun {
  rt::RunSummary s;
  SyscallTrace trace;
  Profile p;
  long allocations = 0;
  std::uint64_t board_frames_sent = 0;
  bool tip = false;
  std::uint64_t feed_rows = 0, feed_datagrams_received = 0;  ///< with the view's feed attached
};

// A UDP socket on 127.0.0.1 that the view's feed sends to (the test counts what arrives).
struct ViewSocket {
  int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  int port = 0;
  ViewSocket() {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    socklen_t len = sizeof(a);
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
    port = ntohs(a.sin_port);
    int big = 1 << 22;  // room for the whole run: the count below is then every datagram sent
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &big, sizeof(big));
  }
  ~ViewSocket() { ::close(fd); }
  std::uint64_t drain() const {
    std::uint64_t n = 0;
    char buf[65536];
    while (::recv(fd, buf, sizeof(buf), MSG_DONTWAIT) > 0) ++n;
    return n;
  }
};

// Runs `run(loop)` on the counted thread and profiles its calls.
template <class Run>
void counted(DisciplineRun& r, rt::RigLoop& loop, int link_fd, Run&& run) {
  r.trace = softgrip::test::syscallsDuring(
      [&] { r.allocations = softgrip::test::heapAllocationsDuring([&] { run(); }); });
  r.s = loop.summary();
  r.p = profile(r.trace, link_fd, r.tip);
}

// feed: with the live view's feed attached to the log (RecordPublisher): its sends are the
// log thread's, so the loop thread's calls must not change.
DisciplineRun fingerRun(long steps, bool feed = false) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  SignalController ctrl(0.5);  // with signals: the row copies them
  rt::LogWriter log("", ctrl.signals().names());  // (its thread starts here, unfiltered)
  ViewSocket view;
  std::unique_ptr<rt::RecordPublisher> pub;
  if (feed) {
    pub = std::make_unique<rt::RecordPublisher>("127.0.0.1:" + std::to_string(view.port), log.header(),
                                                log.columnNames().size());
    log.attach(pub.get());
  }
  rt::RigLoop loop(link, testLoopConfig(), log);
  std::atomic<bool> stop{false};
  const rt::ReferenceFn ref = stopAfterSteps(zeroReference, steps, stop);
  DisciplineRun r;
  counted(r, loop, link.fd(), [&] { loop.run(ctrl, ref, -1, stop); });  // (run() closes the log)
  r.board_frames_sent = board.events().frames_sent;
  if (pub) {
    r.feed_rows = pub->rowsSent() + pub->rowsDropped();
    r.feed_datagrams_received = view.drain();
    EXPECT_EQ(r.feed_datagrams_received, pub->datagramsSent());
  }
  return r;
}

DisciplineRun fingertipRun(long steps) {
  PtyPair pty;
  BoardThread board(pty.master);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  CartesianAdaptiveController2 ctrl(FingerModel2::thesis());
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Tip);
  io::TipReceiver tips("127.0.0.1:0");
  TipTracker tracker(tips.port());
  rt::RigLoopConfig cfg = testLoopConfig();
  cfg.tip_max_age_s = 1.0;  // (the tip watchdog is test_rig_loop_tip.cpp's: a host stall must not end this run)
  rt::RigLoop loop(link, cfg, log);
  loop.setTipSource(&tips);
  std::atomic<bool> stop{false};
  const rt::TipReferenceFn ref = stopAfterSteps(rt::TipReferenceFn(tipReference), steps, stop);
  DisciplineRun r;
  r.tip = true;
  counted(r, loop, link.fd(), [&] { loop.run(ctrl, ref, -1, stop); });
  r.board_frames_sent = board.events().frames_sent;
  return r;
}

DisciplineRun gripperRun(long steps) {
  PtyPair pty;
  BoardThread board(pty.master, {}, 4);
  auto link = io::SerialTransport::fromFd(pty.slave, "pty slave");
  FixedGripperController ctrl(Vec<4>(0.2, 0.4, 0.6, 0.8));
  rt::LogWriter log("", ctrl.signals().names(), rt::LogSpace::Gripper);
  rt::RigLoop loop(link, gripperLoopConfig(), log);
  std::atomic<bool> stop{false};
  const rt::GripperReferenceFn ref = stopAfterSteps(rt::GripperReferenceFn(gripperReference), steps, stop);
  DisciplineRun r;
  counted(r, loop, link.fd(), [&] { loop.run(ctrl, ref, -1, stop); });
  r.board_frames_sent = board.events().frames_sent;
  return r;
}

// The rules of one run (see the file's comment), each against the loop's own summary.
void expectDiscipline(const DisciplineRun& r, long steps, const char* kind) {
  const rt::RunSummary& s = r.s;
  const Profile& p = r.p;
  SCOPED_TRACE(std::string(kind) + " run of " + std::to_string(steps) + " steps: " + std::to_string(s.periods) +
               " periods (" + std::to_string(s.periods_skipped) + " deadlines skipped, " +
               std::to_string(s.stale_periods) + " stale); loop thread: " + r.trace.describe());
  ASSERT_EQ(s.fault, rt::Fault::None) << s.fault_message;
  ASSERT_GT(p.periods, steps / 2);
  // the allowed set only, in every complete period
  EXPECT_TRUE(p.disallowed.empty()) << "in " << p.periods << " periods the loop thread also made: "
                                    << names(p.disallowed, p.periods);
  for (const std::string& b : p.broken) ADD_FAILURE() << b;
  // one sleep per period run: the loop sleeps to each deadline once, and nowhere else
  EXPECT_EQ(p.loop_sleeps, s.periods);
  // one command write per logged row (every period after the first frame logs one; the run
  // stops after a step, so the final period - not a complete one - commanded too)
  const long rows = static_cast<long>(s.log_rows + s.log_dropped);
  EXPECT_EQ(p.commanded + 1, rows);
  // the whole run's link writes: the handshake's Hellos (one per 50 ms without an answer),
  // the commands, and the vent (Vent + zero command, three times)
  EXPECT_GE(p.setup_writes, 1);
  EXPECT_EQ(p.teardown_writes - p.teardown_write_waits, 1 + 6);
  EXPECT_EQ(s.tx_dropped, 0u);
  // the link's reads: one per poll that found data; with the board's 1 kHz frames, at most
  // two per frame it sent (a frame split across the pty's buffers) and one more per period
  EXPECT_LE(p.reads, 2 * static_cast<long>(r.board_frames_sent) + p.periods);
  EXPECT_GE(p.zero_polls, p.periods);
  EXPECT_LE(p.zero_polls, p.reads + p.periods);
  if (r.tip) {
    // the tip stream: one recv per datagram received, and one (EAGAIN) per period that read it
    EXPECT_EQ(p.total_tip_recvs, static_cast<long>(s.tip.received) + rows);
    EXPECT_GT(s.tip.accepted, 0u);
  } else {
    EXPECT_EQ(p.total_tip_recvs, 0);
  }
  std::printf("%s, %ld steps: %lld periods (%lld skipped, %lld stale), %ld complete: per period %.2f reads, "
              "%.2f zero polls, %.3f writes (%ld waits), %.2f tip recvs, %ld clock_gettime; max reads in a "
              "period %ld; setup: %s; teardown: %s; heap allocations %ld\n",
              kind, steps, static_cast<long long>(s.periods), static_cast<long long>(s.periods_skipped),
              static_cast<long long>(s.stale_periods), p.periods, double(p.reads) / p.periods,
              double(p.zero_polls) / p.periods, double(p.writes) / p.periods, p.write_waits,
              double(p.tip_recvs) / p.periods, p.clock_gettimes, p.max_reads, names(p.setup).c_str(),
              names(p.teardown).c_str(), r.allocations);
}

// Short and long: the long run's extra periods explain every extra call (the sleeps: one per
// period), and add no allocation and no call outside the allowed set anywhere in the run.
void expectSameOutsideThePeriods(const DisciplineRun& a, const DisciplineRun& b) {
  EXPECT_EQ(b.allocations, a.allocations) << "the loop allocates per period: " << b.allocations - a.allocations
                                          << " more heap allocations in " << b.s.periods - a.s.periods
                                          << " more periods";
  EXPECT_EQ(b.p.loop_sleeps - a.p.loop_sleeps, b.s.periods - a.s.periods);
}

constexpr long kShort = 100, kLong = 400;

}  // namespace

TEST(RtDiscipline, FingerLoopMakesOnlyTheLinksCallsAndOneSleepPerPeriod) {
  const DisciplineRun a = fingerRun(kShort), b = fingerRun(kLong);
  expectDiscipline(a, kShort, "finger");
  expectDiscipline(b, kLong, "finger");
  expectSameOutsideThePeriods(a, b);
}

TEST(RtDiscipline, TheViewFeedAddsNoCallAndNoAllocationToTheLoopThread) {
  const DisciplineRun a = fingerRun(kShort, true), b = fingerRun(kLong, true);
  expectDiscipline(a, kShort, "finger with the view feed");
  expectDiscipline(b, kLong, "finger with the view feed");
  expectSameOutsideThePeriods(a, b);
  for (const DisciplineRun* r : {&a, &b}) {
    EXPECT_EQ(r->feed_rows, r->s.log_rows) << "every row the log wrote went to the feed (sent or dropped)";
    EXPECT_GT(r->feed_datagrams_received, 0u);
  }
}

TEST(RtDiscipline, FingertipLoopAddsOnlyTheTipStreamsNonBlockingReads) {
  const DisciplineRun a = fingertipRun(kShort), b = fingertipRun(kLong);
  expectDiscipline(a, kShort, "fingertip");
  expectDiscipline(b, kLong, "fingertip");
  expectSameOutsideThePeriods(a, b);
}

TEST(RtDiscipline, GripperLoopMakesOnlyTheLinksCallsAndOneSleepPerPeriod) {
  const DisciplineRun a = gripperRun(kShort), b = gripperRun(kLong);
  expectDiscipline(a, kShort, "gripper");
  expectDiscipline(b, kLong, "gripper");
  expectSameOutsideThePeriods(a, b);
}
