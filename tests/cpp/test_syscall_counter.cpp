// The syscall counter must catch every kind of call a real-time period could slip in: a
// write, a sleep, a lock that waits (futex), getrusage; it must count exactly, see only the
// thread under test, and say by name what it saw. A counter that missed one of these would let
// the discipline test (tests/cpp/rt/test_rt_discipline.cpp) pass falsely.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "syscall_counter.hpp"

using softgrip::test::Syscall;
using softgrip::test::syscallName;
using softgrip::test::syscallsDuring;
using softgrip::test::SyscallTrace;

namespace {
struct DevNull {
  int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  ~DevNull() { ::close(fd); }
};

long sleeps(const SyscallTrace& t) { return t.count(SYS_nanosleep) + t.count(SYS_clock_nanosleep); }
}  // namespace

TEST(SyscallCounter, CatchesAWriteToDevNullWithItsArguments) {
  DevNull null;
  ASSERT_GE(null.fd, 0);
  const SyscallTrace t = syscallsDuring([&] { (void)!::write(null.fd, "x", 1); });
  ASSERT_EQ(t.calls.size(), 1u) << t.describe();
  EXPECT_EQ(t.calls[0].nr, SYS_write);
  EXPECT_EQ(t.calls[0].args[0], static_cast<std::uint64_t>(null.fd));
  EXPECT_EQ(t.calls[0].args[2], 1u);
  EXPECT_EQ(t.describe(), "write 1");
}

TEST(SyscallCounter, CountsExactlyNWrites) {
  DevNull null;
  for (int n : {0, 1, 7, 1000}) {
    const SyscallTrace t = syscallsDuring([&] {
      for (int i = 0; i < n; ++i) (void)!::write(null.fd, "", 0);
    });
    EXPECT_EQ(t.count(SYS_write), n);
    EXPECT_EQ(static_cast<long>(t.calls.size()), n) << t.describe();
  }
}

TEST(SyscallCounter, CatchesSleeps) {
  // nanosleep and usleep (glibc may implement both with clock_nanosleep: either counts)
  SyscallTrace t = syscallsDuring([] {
    const timespec ts{0, 1000};
    nanosleep(&ts, nullptr);
  });
  EXPECT_EQ(sleeps(t), 1) << t.describe();
  t = syscallsDuring([] { usleep(1); });
  EXPECT_EQ(sleeps(t), 1) << t.describe();
  t = syscallsDuring([] { std::this_thread::sleep_for(std::chrono::microseconds(1)); });
  EXPECT_EQ(sleeps(t), 1) << t.describe();
  // the loop's own sleep: clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, ...), told apart
  // from a relative one by its arguments
  t = syscallsDuring([] {
    timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &now, nullptr);
  });
  ASSERT_EQ(t.count(SYS_clock_nanosleep), 1) << t.describe();
  for (const Syscall& c : t.calls)
    if (c.nr == SYS_clock_nanosleep) {
      EXPECT_EQ(c.args[0], static_cast<std::uint64_t>(CLOCK_MONOTONIC));
      EXPECT_EQ(c.args[1], static_cast<std::uint64_t>(TIMER_ABSTIME));
    }
}

TEST(SyscallCounter, CatchesGetrusage) {
  const SyscallTrace t = syscallsDuring([] {
    rusage u;
    getrusage(RUSAGE_THREAD, &u);
    getrusage(RUSAGE_THREAD, &u);
  });
  EXPECT_EQ(t.count(SYS_getrusage), 2) << t.describe();
  EXPECT_NE(t.describe().find("getrusage 2"), std::string::npos) << t.describe();
}

// A std::mutex waits in futex(2) only when it is contended: here another thread holds it for
// 30 ms. Uncontended, lock and unlock are atomics and no call at all: the counter (any
// syscall counter) cannot see such a lock, only the wait it causes when contended.
TEST(SyscallCounter, CatchesTheFutexOfAContendedMutexAndNotAnUncontendedOne) {
  std::mutex m;
  std::atomic<bool> held{false};
  std::thread holder([&] {
    std::lock_guard<std::mutex> g(m);
    held = true;
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
  });
  const SyscallTrace t = syscallsDuring([&] {
    while (!held.load()) {
    }
    std::lock_guard<std::mutex> g(m);
  });
  holder.join();
  EXPECT_GE(t.count(SYS_futex), 1) << t.describe();
  const SyscallTrace quiet = syscallsDuring([&] { std::lock_guard<std::mutex> g(m); });
  EXPECT_EQ(quiet.calls.size(), 0u) << quiet.describe();
}

TEST(SyscallCounter, CountsOnlyTheThreadUnderTest) {
  DevNull null;
  const SyscallTrace t = syscallsDuring([&] {
    std::thread other([&] {
      for (int i = 0; i < 50; ++i) (void)!::write(null.fd, "", 0);
    });
    other.join();
  });
  EXPECT_EQ(t.count(SYS_write), 0) << t.describe();
  EXPECT_GE(t.other_threads, 50);  // the helper's writes were reported and let run
}

// A thread f leaves running keeps making calls under the inherited filter: the counter
// returns when the thread under test has ended, and the leftover is still answered.
TEST(SyscallCounter, ReturnsWhileAThreadFCreatedKeepsCalling) {
  std::atomic<bool> finished{false};
  const SyscallTrace t = syscallsDuring([&] {
    std::thread([&finished] {
      for (int i = 0; i < 2000; ++i) std::this_thread::sleep_for(std::chrono::microseconds(50));
      finished = true;
    }).detach();
  });
  EXPECT_EQ(sleeps(t), 0) << t.describe();
  while (!finished.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

TEST(SyscallCounter, RethrowsWhatTheFunctionThrows) {
  EXPECT_THROW(syscallsDuring([] { throw std::logic_error("from f"); }), std::logic_error);
}

TEST(SyscallCounter, NamesTheCallsThatMatter) {
  EXPECT_EQ(syscallName(SYS_read), "read");
  EXPECT_EQ(syscallName(SYS_write), "write");
  EXPECT_EQ(syscallName(SYS_clock_nanosleep), "clock_nanosleep");
  EXPECT_EQ(syscallName(SYS_futex), "futex");
  EXPECT_EQ(syscallName(SYS_getrusage), "getrusage");
  EXPECT_EQ(syscallName(SYS_recvfrom), "recvfrom");
  EXPECT_EQ(syscallName(99999), "syscall_99999");
}
