// Real-time set-up of the calling thread as an explicit choice (libfranka's
// RealtimeConfig): Enforce = failure is an error, Try = failure is a warning, Ignore = do
// not even try (development machines, CI).
#pragma once

#include <string>

namespace softgrip::rt {

enum class RealtimeMode { Enforce, Try, Ignore };

/// Parses "enforce" | "try" | "ignore"; throws std::invalid_argument otherwise.
RealtimeMode parseRealtimeMode(const std::string& s);

struct RealtimeResult {
  bool fifo = false;      ///< SCHED_FIFO granted
  bool locked = false;    ///< mlockall(MCL_CURRENT | MCL_FUTURE) granted
  bool pinned = false;    ///< pinned to the requested CPU
  std::string warnings;   ///< one line per refused request
};

/// Requests SCHED_FIFO at `priority` (1..99), locks all memory, pins to `cpu` (-1: no
/// pinning) and pre-faults `stack_bytes` of stack. @throw softgrip::rt::RealtimeError under
/// Enforce if SCHED_FIFO or mlockall is refused. lock_memory = false skips mlockall (threads
/// of a process that already locked its memory).
RealtimeResult setupRealtime(RealtimeMode mode, int priority, int cpu, std::size_t stack_bytes = 256 * 1024,
                             bool lock_memory = true);

}  // namespace softgrip::rt
