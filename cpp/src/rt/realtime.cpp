#include "softgrip/rt/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "softgrip/rt/errors.hpp"

namespace softgrip::rt {

RealtimeMode parseRealtimeMode(const std::string& s) {
  if (s == "enforce") return RealtimeMode::Enforce;
  if (s == "try") return RealtimeMode::Try;
  if (s == "ignore") return RealtimeMode::Ignore;
  throw std::invalid_argument("must be \"enforce\", \"try\" or \"ignore\", not \"" + s + "\"");
}

namespace {
__attribute__((noinline)) void prefaultStack(std::size_t bytes) {
  volatile unsigned char* buf = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) buf[i] = 0;
}
}  // namespace

RealtimeResult setupRealtime(RealtimeMode mode, int priority, int cpu, std::size_t stack_bytes,
                             bool lock_memory) {
  RealtimeResult r;
  if (mode == RealtimeMode::Ignore) return r;
  sched_param sp{};
  sp.sched_priority = priority;
  const int e1 = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  r.fifo = e1 == 0;
  if (!r.fifo)
    r.warnings += std::string("SCHED_FIFO priority ") + std::to_string(priority) + " refused: " +
                  std::strerror(e1) + " (run as root or grant CAP_SYS_NICE / rtprio in limits.conf)\n";
  r.locked = !lock_memory || mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!r.locked)
    r.warnings += std::string("mlockall refused: ") + std::strerror(errno) +
                  " (raise memlock in limits.conf)\n";
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    r.pinned = pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
    if (!r.pinned) r.warnings += "cannot pin to CPU " + std::to_string(cpu) + "\n";
  }
  if (stack_bytes > 0) prefaultStack(stack_bytes);
  if (mode == RealtimeMode::Enforce && (!r.fifo || !r.locked))
    throw RealtimeError("real-time was set to \"enforce\" but: " + r.warnings);
  return r;
}

}  // namespace softgrip::rt
