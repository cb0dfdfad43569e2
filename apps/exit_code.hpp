// Exit codes of softgrip-rig, one per error type (docs/rig.md, "Faults"). They belong to the
// app, not to the layers whose errors they report (io/errors.hpp, rt/errors.hpp).
#pragma once

namespace softgrip::apps {

enum class ExitCode : int {
  Ok = 0,               ///< normal end, or SIGINT/SIGTERM
  ConfigError = 2,      ///< bad command line or rig.toml; nothing was opened
  TransportError = 3,   ///< device/interface missing, read/write failed, link closed
  ProtocolError = 4,    ///< handshake never answered, board reported an error
  VersionMismatch = 5,  ///< the board speaks another protocol version; refused to start
  WatchdogTimeout = 6,  ///< no valid sensor frame within the watchdog time
  SensorFault = 7,      ///< non-finite or out-of-range reading, or the controller refused its measurement or dt
  RealtimeError = 8,    ///< real-time "enforce" requested but not permitted
  ReferenceFault = 9,   ///< the reference given to the controller was non-finite
  TipStale = 10,        ///< fingertip controller: no valid tip within tip.max_age_ms (on_stale = vent)
};

}  // namespace softgrip::apps
