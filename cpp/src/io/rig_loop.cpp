#include "softgrip/rt/rig_loop.hpp"

#include "softgrip/rt/monotonic_clock.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "softgrip/rt/supervisor.hpp"
#include "softgrip/rt/watchdog.hpp"

namespace softgrip::rt {

const char* faultName(Fault f) {
  switch (f) {
    case Fault::None: return "none";
    case Fault::Transport: return "TransportError";
    case Fault::Protocol: return "ProtocolError";
    case Fault::Version: return "VersionMismatch";
    case Fault::Watchdog: return "WatchdogTimeout";
    case Fault::Sensor: return "SensorFault";
  }
  return "?";
}

std::string RunSummary::report() const {
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "periods run        %lld\n"
                "overruns           %lld (periods skipped %lld)\n"
                "jitter median/p99/max  %.1f / %.1f / %.1f us\n"
                "exec max           %.1f us\n"
                "frames ok / lost / rejected / foreign-version  %llu / %llu / %llu / %llu\n"
                "stale periods      %llu\n"
                "tx dropped         %llu\n"
                "log rows / dropped %llu / %llu\n"
                "commands clamped   %ld\n"
                "faults             %s%s%s\n"
                "vent               %s%s\n",
                static_cast<long long>(periods), static_cast<long long>(overruns),
                static_cast<long long>(periods_skipped), jitter_median_ns / 1e3,
                jitter_p99_ns / 1e3, jitter_max_ns / 1e3, exec_max_ns / 1e3,
                static_cast<unsigned long long>(frames_ok), static_cast<unsigned long long>(frames_lost),
                static_cast<unsigned long long>(frames_rejected),
                static_cast<unsigned long long>(version_mismatches),
                static_cast<unsigned long long>(stale_periods), static_cast<unsigned long long>(tx_dropped),
                static_cast<unsigned long long>(log_rows), static_cast<unsigned long long>(log_dropped),
                commands_clamped, fault == Fault::None ? "none" : faultName(fault),
                fault == Fault::None ? "" : ": ", fault_message.c_str(),
                vent_sent ? "sent" : "NOT sent", vent_sent ? (vent_confirmed ? ", confirmed by the board" : ", not confirmed by the board") : "");
  std::string s = buf;
  if (vent_after_fault_ms >= 0) {
    std::snprintf(buf, sizeof(buf), "vent after fault   %.2f ms\n", vent_after_fault_ms);
    s += buf;
  }
  return s;
}

RigLoop::RigLoop(io::Transport& link, const RigLoopConfig& cfg, LogWriter& log)
    : link_(link), cfg_(cfg), log_(log) {
  for (int i = 0; i < 2; ++i) io::validate(cfg_.segment[i], "segment[" + std::to_string(i + 1) + "]");
  if (!(cfg_.rate_hz > 0 && cfg_.rate_hz <= 10000)) throw std::invalid_argument("loop.rate_hz: must be in (0, 10000]");
  if (!(cfg_.watchdog_s > 0)) throw std::invalid_argument("safety.watchdog_ms: must be > 0");
}

void RigLoop::vent() {
  io::ValveCommand zero;
  for (int i = 0; i < 2; ++i) zero.valve[cfg_.segment[i].valve.channel] = cfg_.segment[i].valve.toCounts(0.0);
  bool sent = false;
  for (int k = 0; k < 3; ++k) {
    try {
      sent |= link_.send(io::Message{tx_seq_++, io::Vent{}});
      // before a completed handshake no valve command is ever sent, not even a zero one
      if (handshake_done_) link_.send(io::Message{tx_seq_++, zero});
    } catch (const io::TransportError&) {
      // the link is gone: nothing more can be done from here; the board's own command
      // watchdog vents (docs/rig.md)
    }
  }
  if (sent) {
    summary_.vent_sent = true;
    if (fault_ns_ != 0) summary_.vent_after_fault_ms = (monotonicNs() - fault_ns_) / 1e6;
  }
  const std::int64_t until = monotonicNs() + 100000000;
  io::Message m;
  try {
    while (!summary_.vent_confirmed && monotonicNs() < until) {
      if (link_.receive(m, std::chrono::milliseconds(5)) != io::RecvStatus::Message) continue;
      if (const auto* f = std::get_if<io::SensorFrame>(&m.payload))
        summary_.vent_confirmed = (f->status & io::kValvesVented) != 0;
    }
  } catch (const io::TransportError&) {
  }
}

bool RigLoop::handshake(const std::atomic<bool>& stop) {
  const std::int64_t t_end = monotonicNs() + static_cast<std::int64_t>(cfg_.handshake_timeout_s * 1e9);
  std::int64_t next_hello = 0;
  io::Message m;
  while (monotonicNs() < t_end) {
    if (stop.load()) return false;
    if (monotonicNs() >= next_hello) {
      link_.send(io::Message{tx_seq_++, io::Hello{}});
      next_hello = monotonicNs() + 50000000;  // repeat every 50 ms: the first may be lost
    }
    const io::RecvStatus r = link_.receive(m, std::chrono::milliseconds(10));
    if (r == io::RecvStatus::ForeignVersion)
      throw io::VersionMismatch(io::kProtocolVersion, link_.stats().last_foreign_version);
    if (r != io::RecvStatus::Message) continue;
    if (const auto* a = std::get_if<io::HelloAck>(&m.payload)) {
      if (a->version != io::kProtocolVersion) throw io::VersionMismatch(io::kProtocolVersion, a->version);
      handshake_done_ = true;
      return true;
    }
    if (const auto* e = std::get_if<io::ErrorReport>(&m.payload))
      throw io::ProtocolError("board reported error " + std::to_string(e->code) + " during the handshake");
  }
  throw io::ProtocolError("no handshake answer (HelloAck) from " + link_.describe() + " within " +
                          std::to_string(cfg_.handshake_timeout_s) + " s");
}

void RigLoop::run(ControllerT<2>& controller, const ReferenceFn& reference, double duration_s,
                  const std::atomic<bool>& stop) {
  // Before anything is sent: a log opened for other signals would mislabel its columns.
  if (controller.signals().size() != log_.signalCount())
    throw std::invalid_argument("the log was opened for " + std::to_string(log_.signalCount()) +
                                " controller signals, controller '" + controller.name() + "' has " +
                                std::to_string(controller.signals().size()) +
                                ": open the LogWriter with controller.signals().names()");
  summary_ = RunSummary{};
  fault_ns_ = 0;
  handshake_done_ = false;
  try {
    if (handshake(stop)) loop(controller, reference, duration_s, stop);
  } catch (const io::VersionMismatch& e) {
    summary_.fault = Fault::Version;
    summary_.fault_message = e.what();
    vent();
    finishSummary();
    throw;
  } catch (const io::ProtocolError& e) {
    summary_.fault = Fault::Protocol;
    summary_.fault_message = e.what();
    vent();
    finishSummary();
    throw;
  } catch (const io::TransportError& e) {
    summary_.fault = Fault::Transport;
    summary_.fault_message = e.what();
    vent();
    finishSummary();
    throw;
  } catch (...) {
    summary_.fault_message = "unexpected exception";
    vent();
    finishSummary();
    throw;
  }
  vent();
  finishSummary();
  switch (summary_.fault) {
    case Fault::Watchdog: throw io::WatchdogTimeout(summary_.fault_message);
    case Fault::Sensor: throw io::SensorFault(summary_.fault_message);
    case Fault::Protocol: throw io::ProtocolError(summary_.fault_message);
    default: break;
  }
}

void RigLoop::finishSummary() {
  log_.close();
  const io::LinkStats ls = link_.stats();
  summary_.frames_rejected = ls.frames_rejected;
  summary_.version_mismatches = ls.version_mismatches;
  summary_.tx_dropped = ls.tx_dropped;
  summary_.periods = timing_.count();
  summary_.overruns = timing_.overruns();
  summary_.jitter_median_ns = timing_.quantileNs(0.5);
  summary_.jitter_p99_ns = timing_.quantileNs(0.99);
  summary_.jitter_max_ns = timing_.maxNs();
  summary_.log_rows = log_.written();
  summary_.log_dropped = log_.dropped();
}

void RigLoop::loop(ControllerT<2>& controller, const ReferenceFn& reference, double duration_s,
                   const std::atomic<bool>& stop) {
  const std::int64_t period = static_cast<std::int64_t>(std::llround(1e9 / cfg_.rate_hz));
  const double dt_nominal = period * 1e-9;  // controller dt for the first frame
  // Duration is wall time: deadlines skipped after an overrun do not extend the run.
  const std::int64_t n_periods = duration_s > 0 ? static_cast<std::int64_t>(std::llround(duration_s * cfg_.rate_hz)) : -1;
  Supervisor supervisor(cfg_.segment, cfg_.rate_limit_bar_per_s);
  Watchdog watchdog(static_cast<std::int64_t>(cfg_.watchdog_s * 1e9));
  const io::SegmentCalibration* seg = cfg_.segment;

  // Wait for the first sensor frame (the board starts streaming after the handshake) so the
  // controller is reset from a real measurement; the watchdog covers this wait too.
  MeasurementT<2> m;
  m.q.setZero();
  m.p.setZero();
  m.dq.setZero();
  m.has_dq = false;  // the controllers filter their own velocity from q
  io::Message msg;
  io::SensorFrame last{};
  bool have_frame = false, seq_known = false;
  std::uint16_t last_seq = 0, used_seq = 0;
  std::int64_t last_frame_ns = 0;
  char why[256] = {};
  ReferenceT<2> ref;
  ref.q.setZero();
  ref.dq.setZero();
  ref.ddq.setZero();

  const std::int64_t t_start = monotonicNs();
  watchdog.arm(t_start);
  std::int64_t deadline = t_start;
  bool controller_started = false;
  std::uint32_t board_t0_us = 0, prev_board_us = 0;
  Vec2 u = Vec2::Zero();

  for (;;) {
    if (stop.load(std::memory_order_relaxed)) break;
    if (n_periods >= 0 && deadline - t_start >= n_periods * period) break;
    sleepUntilNs(deadline);
    const std::int64_t wake = monotonicNs();
    timing_.addLatency(wake - deadline);

    // 1. Everything the board sent since the last period; the newest sensor frame wins.
    bool fresh = false;
    for (;;) {
      const io::RecvStatus r = link_.receive(msg, std::chrono::nanoseconds(0));
      if (r == io::RecvStatus::Timeout) break;
      if (r == io::RecvStatus::ForeignVersion) {
        summary_.fault = Fault::Protocol;
        std::snprintf(why, sizeof(why), "frame of protocol version %d received during the run",
                      link_.stats().last_foreign_version);
        break;
      }
      if (const auto* f = std::get_if<io::SensorFrame>(&msg.payload)) {
        if (seq_known) {
          const std::uint16_t gap = static_cast<std::uint16_t>(msg.seq - last_seq);
          if (gap > 1 && gap < 0x8000) summary_.frames_lost += gap - 1u;
        }
        seq_known = true;
        last_seq = msg.seq;
        last = *f;
        ++summary_.frames_ok;
        fresh = true;
      } else if (const auto* e = std::get_if<io::ErrorReport>(&msg.payload)) {
        summary_.fault = Fault::Protocol;
        std::snprintf(why, sizeof(why), "board reported error code %u detail %u", e->code, e->detail);
        break;
      }
    }
    if (summary_.fault != Fault::None) {
      fault_ns_ = monotonicNs();
      summary_.fault_message = why;
      break;
    }
    if (fresh) {
      watchdog.feed(wake);
      last_frame_ns = wake;
      have_frame = true;
      used_seq = last_seq;
    } else {
      ++summary_.stale_periods;
    }

    // 2. Watchdog: no valid frame for too long -> vent.
    if (watchdog.expired(wake)) {
      fault_ns_ = wake;
      summary_.fault = Fault::Watchdog;
      std::snprintf(why, sizeof(why), "no valid sensor frame for %.1f ms (watchdog %.1f ms)",
                    watchdog.sinceLastFeed(wake) / 1e6, cfg_.watchdog_s * 1e3);
      summary_.fault_message = why;
      break;
    }
    if (!have_frame) {  // still waiting for the first frame: no command yet
      deadline += period;
      continue;
    }

    // 3. Calibrate and judge the reading.
    if (fresh) {
      if ((last.status & io::kValvesVented) && controller_started) {
        // The board vented on its own (its command watchdog fired: our commands stopped
        // reaching it). Commanding on would be blind: stop.
        fault_ns_ = monotonicNs();
        summary_.fault = Fault::Protocol;
        summary_.fault_message = "the board reports it vented on its own (its command watchdog fired)";
        break;
      }
      if (last.status & io::kReadingInvalid) {
        fault_ns_ = monotonicNs();
        summary_.fault = Fault::Sensor;
        summary_.fault_message = "board flagged a reading invalid (non-finite sensor value)";
        break;
      }
      for (int i = 0; i < 2; ++i) {
        m.q[i] = seg[i].flex.toUnits(last.flex[seg[i].flex.channel]);
        m.p[i] = seg[i].pressure.toUnits(last.pressure[seg[i].pressure.channel]);
      }
      if (!supervisor.readingOk(m.q, m.p, why, sizeof(why))) {
        fault_ns_ = monotonicNs();
        summary_.fault = Fault::Sensor;
        summary_.fault_message = why;
        break;
      }
    }
    const double t = (wake - t_start) * 1e-9;

    // 4. The controller runs on the sensor's time base: once per new frame, with dt from the
    // board's timestamps (two free-running clocks drift, so a period may see no new frame
    // or two; stepping on repeated samples would corrupt the controller's velocity
    // estimate). Without a new frame the last command is held (and re-sent, which keeps
    // the board's own command watchdog fed).
    if (fresh) {
      double dt = dt_nominal;
      if (!controller_started) {
        controller.reset(m);
        controller_started = true;
        board_t0_us = last.board_time_us;
      } else {
        dt = static_cast<std::uint32_t>(last.board_time_us - prev_board_us) * 1e-6;  // wraps
        if (!(dt > 0.0)) dt = dt_nominal;  // a board that does not stamp its frames
      }
      prev_board_us = last.board_time_us;
      m.t = static_cast<std::uint32_t>(last.board_time_us - board_t0_us) * 1e-6;
      reference(m.t, ref);
      const Vec2& u_ctrl = controller.step(dt, m, ref);
      if (controller.fault() != ControllerFault::Ok) {
        fault_ns_ = monotonicNs();
        summary_.fault = Fault::Sensor;
        std::snprintf(why, sizeof(why), "controller reported fault: %s", toString(controller.fault()));
        summary_.fault_message = why;
        break;
      }
      u = supervisor.command(u_ctrl, dt);
    }

    // 5. Valve command.
    io::ValveCommand cmd;
    for (int i = 0; i < 2; ++i) cmd.valve[seg[i].valve.channel] = seg[i].valve.toCounts(u[i]);
    link_.send(io::Message{tx_seq_++, cmd});
    const std::int64_t done = monotonicNs();

    // 6. Log row (lock-free; the logging thread writes it).
    LogRow row;
    row.t = t;
    for (int i = 0; i < 2; ++i) {
      row.p_cmd[i] = u[i];
      row.p[i] = m.p[i];
      row.q[i] = m.q[i];
      row.qd[i] = ref.q[i];
    }
    row.latency_us = (wake - deadline) / 1e3;
    row.exec_us = (done - wake) / 1e3;
    row.frame_age_us = (wake - last_frame_ns) / 1e3;
    row.board_time_us = last.board_time_us;
    row.seq = used_seq;
    copySignals(controller.signals(), row);  // after the last step (held when stale)
    if (done - wake > summary_.exec_max_ns) summary_.exec_max_ns = done - wake;

    // 7. Next absolute deadline; a period that ends past it is an overrun, and deadlines
    // already missed are skipped rather than run back to back.
    deadline += period;
    if (done > deadline) {
      timing_.addOverrun();
      row.overrun = 1;
      while (deadline < done) {
        deadline += period;
        ++summary_.periods_skipped;
      }
    }
    log_.push(row);
  }
  summary_.commands_clamped = supervisor.clampedCount();
}

}  // namespace softgrip::rt
