// Typed errors of the rig link (libfranka style): one type for every way the link can fail.
// The reaction to each is fixed by the rig loop (docs/rig.md, "Faults"): every one of them
// vents all chambers before the exception leaves RigLoop::run(), and softgrip-rig maps each
// to its own exit code (apps/exit_code.hpp). The loop's own errors are in rt/errors.hpp.
#pragma once

#include <stdexcept>
#include <string>

namespace softgrip::io {

/// Opening, reading or writing the device failed, or the link closed.
/// Reaction: vent (best effort: the link itself may be gone), exit 3.
class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The peer broke the protocol in a way that cannot be skipped frame by frame (no handshake
/// answer, an Error message from the board). Single corrupt frames are *not* errors: they are
/// counted and dropped, and only the watchdog turns a run of them into a fault.
/// Reaction: vent, exit 4.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The board answered the handshake (or sent a frame) with another protocol version.
/// Reaction: refuse to start; no valve command is ever sent (a Vent is), exit 5.
class VersionMismatch : public ProtocolError {
 public:
  VersionMismatch(int ours, int theirs)
      : ProtocolError("protocol version mismatch: softgrip-rig speaks v" + std::to_string(ours) +
                      ", the board v" + std::to_string(theirs) + advice(ours, theirs)),
        ours_(ours), theirs_(theirs) {}
  int ours() const { return ours_; }
  int theirs() const { return theirs_; }

 private:
  static std::string advice(int ours, int theirs) {
    if (theirs < ours)
      return " (update the board's firmware to protocol v" + std::to_string(ours) +
             ", or run a softgrip release that speaks v" + std::to_string(theirs) + ")";
    return " (update softgrip to a release that speaks protocol v" + std::to_string(theirs) + ")";
  }
  int ours_, theirs_;
};

/// No valid sensor frame for longer than the watchdog time.
/// Reaction: vent every chamber within one period of the timeout, exit 6.
class WatchdogTimeout : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A calibrated reading is non-finite or outside its configured range, or the controller
/// refused its measurement or time step (a non-finite reference is rt::ReferenceFault).
/// Reaction: vent at once, exit 7.
class SensorFault : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace softgrip::io
