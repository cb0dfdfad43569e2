// The one system-call counter of the C++ tests (the counterpart of heap_allocations.hpp for
// "makes only the system calls the design allows"). syscallsDuring(f) runs f on a fresh
// std::thread that first installs a seccomp filter on itself (prctl(PR_SET_NO_NEW_PRIVS) and
// seccomp(SECCOMP_SET_MODE_FILTER, SECCOMP_FILTER_FLAG_NEW_LISTENER)) whose verdict for every
// system call but exit and exit_group is SECCOMP_RET_USER_NOTIF. The calling thread is the
// supervisor: it receives each notification (SECCOMP_IOCTL_NOTIF_RECV), records the number
// and the six raw arguments, and lets the call run unchanged (SECCOMP_IOCTL_NOTIF_SEND with
// SECCOMP_USER_NOTIF_FLAG_CONTINUE). The thread under test waits in each call until the
// supervisor has answered, so the record is complete and in program order; it is exact,
// whatever the host's load: the kernel reports every call, a fast one as a slow one.
//
// What is counted: the calls of the thread under test while f runs, nothing before f (the
// filter's installation) or after it (the thread's exit). vDSO calls (clock_gettime,
// gettimeofday) make no system call and are not seen unless the vDSO falls back to one.
// A filter is per thread and cannot be removed: it dies with that thread. Threads that f
// creates inherit it; their calls (told apart by the tid in the notification) are let run
// and only counted in other_threads. Threads created before syscallsDuring (a board
// emulator, a log writer constructed outside f) are not filtered at all. A thread f leaves
// running is served by a detached thread until it exits.
//
// Seccomp user notification missing (kernel < 5.5, a container's seccomp profile forbidding
// seccomp(2)) is a thrown SyscallCounterUnavailable with errno's text, which a test reports as
// a FAILURE, not a skip: the CI host has it (kernel 7.x, /proc/sys/kernel/seccomp/
// actions_avail lists user_notif), and a skip there would let the real-time discipline go
// unchecked while CI stays green.
//
// A signal that interrupts a call while the supervisor has it would make the kernel restart
// and report it twice; the tests send none. tests/cpp/test_syscall_counter.cpp proves that a
// write(2), a sleep, a contended std::mutex (futex) and getrusage are caught and that N
// writes count N.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace softgrip::test {

/// One system call of the thread under test: its number and raw arguments.
struct Syscall {
  int nr = -1;
  std::uint64_t args[6] = {};
};

struct SyscallTrace {
  std::vector<Syscall> calls;  ///< the thread under test's calls while f ran, in order
  long other_threads = 0;      ///< calls of threads that f created (let run, not in calls)
  long count(int nr) const;
  std::map<int, long> counts() const;  ///< per syscall number
  /// "clock_nanosleep 201, write 200, poll 1" (most frequent first), for failure messages.
  std::string describe() const;
};

class SyscallCounterUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The name of syscall `nr` on this architecture ("read", "clock_nanosleep", ...), or
/// "syscall_<nr>" for one not in the table.
std::string syscallName(int nr);

/// Runs f() on a fresh thread under the counting filter and returns that thread's calls.
/// An exception from f is rethrown here. Put test assertions outside f (gtest's reporting
/// makes calls of its own).
/// @throw SyscallCounterUnavailable if the filter cannot be installed (errno's text).
SyscallTrace syscallsDuring(const std::function<void()>& f);

}  // namespace softgrip::test
