// Typed errors of the real-time loop itself (the link's own are in io/errors.hpp). As for the
// link's, RigLoop vents every chamber before one leaves RigLoop::run(), and softgrip-rig maps
// each to its own exit code (apps/exit_code.hpp, docs/rig.md "Faults").
#pragma once

#include <stdexcept>

namespace softgrip::rt {

/// The reference the controller was given is non-finite (the controller reported
/// ControllerFault::NonFiniteReference): a fault of the reference generator or its
/// parameters, not of the rig, so it is not a SensorFault. Reaction: vent at once, exit 9.
class ReferenceFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The fingertip controller's tip source fell silent: the newest valid tip is older than
/// tip.max_age_ms (a camera dropout, a tracker that stopped, a stream that never started), and
/// tip.on_stale is "vent". Reaction: vent at once, exit 10.
class TipStale : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Real-time scheduling was set to "enforce" but SCHED_FIFO or mlockall was refused.
/// Reaction: nothing has been opened yet; exit 8.
class RealtimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softgrip::rt
