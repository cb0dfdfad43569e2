// The seccomp user-notification counter of syscall_counter.hpp.
#include "syscall_counter.hpp"

#include <linux/audit.h>
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <thread>
#include <utility>

namespace softgrip::test {

namespace {

#if defined(__x86_64__)
constexpr std::uint32_t kArch = AUDIT_ARCH_X86_64;
#elif defined(__aarch64__)
constexpr std::uint32_t kArch = AUDIT_ARCH_AARCH64;
#elif defined(__i386__)
constexpr std::uint32_t kArch = AUDIT_ARCH_I386;
#else
#error "syscall_counter: add this architecture's AUDIT_ARCH_ constant"
#endif

#define SG_NAME(x) {SYS_##x, #x}
const std::pair<long, const char*> kNames[] = {
    SG_NAME(read), SG_NAME(write), SG_NAME(readv), SG_NAME(writev), SG_NAME(pread64), SG_NAME(pwrite64),
    SG_NAME(recvfrom), SG_NAME(recvmsg), SG_NAME(recvmmsg), SG_NAME(sendto), SG_NAME(sendmsg), SG_NAME(sendmmsg),
    SG_NAME(clock_nanosleep), SG_NAME(nanosleep), SG_NAME(clock_gettime), SG_NAME(gettimeofday), SG_NAME(futex),
    SG_NAME(getrusage), SG_NAME(ppoll), SG_NAME(pselect6), SG_NAME(epoll_pwait), SG_NAME(mmap), SG_NAME(munmap),
    SG_NAME(mremap), SG_NAME(mprotect), SG_NAME(madvise), SG_NAME(brk), SG_NAME(openat), SG_NAME(close),
    SG_NAME(ioctl), SG_NAME(fcntl), SG_NAME(sched_yield), SG_NAME(sched_setscheduler), SG_NAME(sched_getaffinity),
    SG_NAME(sched_setaffinity), SG_NAME(getpid), SG_NAME(gettid), SG_NAME(tgkill), SG_NAME(rt_sigaction),
    SG_NAME(rt_sigprocmask), SG_NAME(rt_sigreturn), SG_NAME(clone), SG_NAME(set_robust_list), SG_NAME(prctl),
    SG_NAME(seccomp), SG_NAME(fstat), SG_NAME(newfstatat), SG_NAME(lseek), SG_NAME(fsync), SG_NAME(fdatasync),
    SG_NAME(exit), SG_NAME(exit_group), SG_NAME(mlock), SG_NAME(mlockall), SG_NAME(socket), SG_NAME(bind),
    SG_NAME(connect), SG_NAME(getsockname), SG_NAME(eventfd2), SG_NAME(dup), SG_NAME(dup3), SG_NAME(pipe2),
    SG_NAME(membarrier), SG_NAME(getcpu), SG_NAME(sysinfo), SG_NAME(times),
#ifdef SYS_poll  // (x86 only: the generic syscall table has ppoll, pselect6, openat, epoll_pwait)
    SG_NAME(poll), SG_NAME(select), SG_NAME(open), SG_NAME(epoll_wait), SG_NAME(time),
#endif
#ifdef SYS_clone3
    SG_NAME(clone3),
#endif
#ifdef SYS_rseq
    SG_NAME(rseq),
#endif
#ifdef SYS_statx
    SG_NAME(statx),
#endif
#ifdef SYS_epoll_pwait2
    SG_NAME(epoll_pwait2),
#endif
};
#undef SG_NAME

// State shared by the thread under test, the supervisor and (when f leaves threads behind)
// the detached server that outlives syscallsDuring.
struct Shared {
  std::atomic<int> installed{0};  // 0 pending, 1 filter in place (fd valid), -1 failed (err)
  int fd = -1, err = 0;
  pid_t tid = 0;
  std::atomic<bool> counting{false}, done{false};
  std::exception_ptr error;
};

// Installs the filter on the calling thread; returns the listener fd or -1 (errno set).
int installFilter() {
  sock_filter prog[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, arch)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, kArch, 1, 0),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
      // the thread's exit is let through unreported: nobody need answer it
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_exit, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, SYS_exit_group, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_USER_NOTIF),
  };
  sock_fprog fprog{static_cast<unsigned short>(sizeof(prog) / sizeof(prog[0])), prog};
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0) return -1;
  return static_cast<int>(syscall(SYS_seccomp, SECCOMP_SET_MODE_FILTER, SECCOMP_FILTER_FLAG_NEW_LISTENER, &fprog));
}

enum class Served { Notification, Hangup, Timeout };

// Answers one notification (CONTINUE: the call runs as made); `record` sees it first.
template <class Record>
Served serveOne(int fd, int timeout_ms, Record&& record) {
  pollfd p{fd, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0 && errno == EINTR) return Served::Timeout;
  if (r <= 0) return Served::Timeout;
  if (!(p.revents & POLLIN)) return (p.revents & (POLLHUP | POLLERR | POLLNVAL)) ? Served::Hangup : Served::Timeout;
  seccomp_notif req;
  std::memset(&req, 0, sizeof(req));  // (the kernel refuses a request that is not zeroed)
  if (ioctl(fd, SECCOMP_IOCTL_NOTIF_RECV, &req) != 0) return Served::Timeout;  // ENOENT: the caller is gone
  record(req);
  seccomp_notif_resp resp;
  std::memset(&resp, 0, sizeof(resp));
  resp.id = req.id;
  resp.flags = SECCOMP_USER_NOTIF_FLAG_CONTINUE;
  ioctl(fd, SECCOMP_IOCTL_NOTIF_SEND, &resp);  // (ENOENT: interrupted meanwhile; nothing to do)
  return Served::Notification;
}

}  // namespace

std::string syscallName(int nr) {
  for (const auto& [n, name] : kNames)
    if (n == nr) return name;
  return "syscall_" + std::to_string(nr);
}

long SyscallTrace::count(int nr) const {
  return static_cast<long>(std::count_if(calls.begin(), calls.end(), [nr](const Syscall& c) { return c.nr == nr; }));
}

std::map<int, long> SyscallTrace::counts() const {
  std::map<int, long> m;
  for (const Syscall& c : calls) ++m[c.nr];
  return m;
}

std::string SyscallTrace::describe() const {
  const std::map<int, long> m = counts();
  std::vector<std::pair<int, long>> v(m.begin(), m.end());
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  std::string s;
  for (const auto& [nr, n] : v) s += (s.empty() ? "" : ", ") + syscallName(nr) + " " + std::to_string(n);
  return s.empty() ? "none" : s;
}

SyscallTrace syscallsDuring(const std::function<void()>& f) {
  auto sh = std::make_shared<Shared>();
  std::thread t([sh, &f] {
    sh->tid = static_cast<pid_t>(syscall(SYS_gettid));
    const int fd = installFilter();
    if (fd < 0) {
      sh->err = errno;
      sh->installed.store(-1, std::memory_order_release);
      return;
    }
    sh->fd = fd;
    sh->installed.store(1, std::memory_order_release);
    // From here every call waits for the supervisor. The flags are plain stores: the kernel's
    // notification path (its lock) orders them before the call the supervisor then sees.
    sh->counting.store(true, std::memory_order_seq_cst);
    try {
      f();
    } catch (...) {
      sh->error = std::current_exception();
    }
    sh->counting.store(false, std::memory_order_seq_cst);
    sh->done.store(true, std::memory_order_seq_cst);
  });
  while (sh->installed.load(std::memory_order_acquire) == 0) std::this_thread::sleep_for(std::chrono::microseconds(50));
  if (sh->installed.load() < 0) {
    t.join();
    throw SyscallCounterUnavailable(
        std::string("syscall counter: seccomp(SECCOMP_SET_MODE_FILTER, SECCOMP_FILTER_FLAG_NEW_LISTENER) with "
                    "SECCOMP_RET_USER_NOTIF failed: ") +
        std::strerror(sh->err) +
        " (needs Linux >= 5.5 with user_notif in /proc/sys/kernel/seccomp/actions_avail, and seccomp(2) allowed)");
  }
  SyscallTrace trace;
  trace.calls.reserve(1 << 16);
  const int fd = sh->fd;
  const pid_t pid = getpid();
  bool hangup = false;
  for (;;) {
    const Served s = serveOne(fd, 10, [&](const seccomp_notif& req) {
      if (static_cast<pid_t>(req.pid) != sh->tid) {
        ++trace.other_threads;
        return;
      }
      if (!sh->counting.load(std::memory_order_seq_cst)) return;
      Syscall c;
      c.nr = req.data.nr;
      for (int i = 0; i < 6; ++i) c.args[i] = req.data.args[i];
      trace.calls.push_back(c);
    });
    if (s == Served::Hangup) {  // no thread uses the filter any more
      hangup = true;
      break;
    }
    // The thread under test is gone (exit is not reported; tgkill says ESRCH once it is),
    // whether or not threads it created keep the notifications coming.
    if (sh->done.load() && syscall(SYS_tgkill, pid, sh->tid, 0) != 0 && errno == ESRCH) break;
  }
  t.join();
  if (hangup) {
    ::close(fd);
  } else {
    // Threads f created still run under the filter: answer them until they end.
    std::thread([fd] {
      while (serveOne(fd, 1000, [](const seccomp_notif&) {}) != Served::Hangup) {
      }
      ::close(fd);
    }).detach();
  }
  if (sh->error) std::rethrow_exception(sh->error);
  return trace;
}

}  // namespace softgrip::test
