#include "softgrip/rt/rig_loop.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <stdexcept>


namespace softgrip::rt {

static_assert(io::kTipFingers == kMaxFingers, "the tip stream's finger ids are the measurement's tips");
static_assert(kMaxLogTips == kMaxFingers, "a log row carries every finger's tip");

namespace {
// A ControlPeriodT of any segment count and reference space, with the supervisor of its
// segments, behind the loop's one LoopPeriod interface. The loop's measurement has room for
// every board segment; the period hands its controller the first N (a copy of a few doubles:
// no allocation, and the values are the loop's bit for bit).
template <int N, class Reference>
class LoopPeriodT final : public LoopPeriod {
 public:
  /// `take_over`: the first command starts from the measured chamber pressures (the control
  /// period's take-over), not from 0 bar. `per_finger`: segments per finger (a hand's).
  LoopPeriodT(ControllerForT<N, Reference>& c, const ReferenceFnT<N, Reference>& r, const io::SegmentCalibration* seg,
              double rate_limit_bar_per_s, bool take_over = false, int per_finger = 2)
      : n_(c.n()), supervisor_(seg, rate_limit_bar_per_s, c.n(), per_finger), p_(c, r, &supervisor_, take_over) {
    m_.q = m_.p = m_.dq = Vec<N>::Zero(n_);
  }
  int segments() const override { return n_; }
  void start(const LoopMeasurement& m) override { p_.start(narrow(m)); }
  bool step(bool fresh, const LoopMeasurement& m, double t, double dt_controller, double dt_command) override {
    return p_.step(fresh, narrow(m), t, dt_controller, dt_command);
  }
  double command(int i) const override { return p_.command()[i]; }
  ControllerFault fault() const override { return p_.controller().fault(); }
  const SignalSet& signals() const override { return p_.controller().signals(); }
  bool readingOk(const LoopMeasurement& m, char* why, std::size_t cap) const override {
    return supervisor_.readingOk(m.q, m.p, why, cap);
  }
  long clampedCount() const override { return supervisor_.clampedCount(); }
  void logReference(LogRow& row) const override {
    static_assert(N == Dynamic || 3 * N <= kMaxLogReference, "a row carries the reference");
    ReferenceTraits<Reference>::write(p_.reference(), Eigen::Map<Eigen::Matrix<double, 1, kMaxLogReference>>(row.reference));
  }

 private:
  const MeasurementT<N>& narrow(const LoopMeasurement& m) {
    m_.t = m.t;
    m_.q = m.q.head(n_);
    m_.p = m.p.head(n_);
    m_.dq = m.dq.head(n_);
    m_.has_dq = m.has_dq;
    m_.tips = m.tips;
    return m_;
  }
  int n_;
  SupervisorT<N> supervisor_;  // (before p_, which points at it)
  ControlPeriodT<N, Reference> p_;
  MeasurementT<N> m_;
};

}  // namespace

const char* faultName(Fault f) {
  switch (f) {
    case Fault::None: return "none";
    case Fault::Transport: return "TransportError";
    case Fault::Protocol: return "ProtocolError";
    case Fault::Version: return "VersionMismatch";
    case Fault::Watchdog: return "WatchdogTimeout";
    case Fault::Sensor: return "SensorFault";
    case Fault::Reference: return "ReferenceFault";
    case Fault::TipStale: return "TipStale";
  }
  return "?";
}

std::string RunSummary::report() const {
  char buf[1024];
  std::string s = "board              " + (board.empty() ? std::string("none answered") : board) + "\n";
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
  s += buf;
  const AdmissionCounts& a = admission;
  std::snprintf(buf, sizeof(buf),
                "out of sequence    %llu (duplicate %llu, reordered %llu, replayed %llu, board time not advancing %llu, "
                "board time jump %llu)\n"
                "adc overruns       %llu\n"
                "dt refused         %llu\n",
                static_cast<unsigned long long>(a.outOfSequence()), static_cast<unsigned long long>(a.duplicates),
                static_cast<unsigned long long>(a.reordered), static_cast<unsigned long long>(a.replayed),
                static_cast<unsigned long long>(a.time_not_advancing), static_cast<unsigned long long>(a.time_jumps),
                static_cast<unsigned long long>(a.adc_overruns),
                static_cast<unsigned long long>(controller_dt_refused));
  s += buf;
  if (tip_source) {
    std::snprintf(buf, sizeof(buf),
                  "tip datagrams      %llu received, %llu accepted, %llu malformed, %llu foreign version, "
                  "%llu foreign finger, %llu out of order, %llu from the future\n"
                  "tip stale periods  %llu (newest valid tip age max %.1f ms)\n",
                  static_cast<unsigned long long>(tip.received), static_cast<unsigned long long>(tip.accepted),
                  static_cast<unsigned long long>(tip.malformed), static_cast<unsigned long long>(tip.foreign_version),
                  static_cast<unsigned long long>(tip.foreign_finger), static_cast<unsigned long long>(tip.out_of_order),
                  static_cast<unsigned long long>(tip.from_future), static_cast<unsigned long long>(tip_stale_periods),
                  tip_age_max_ms);
    s += buf;
  }
  if (vent_after_fault_ms >= 0) {
    std::snprintf(buf, sizeof(buf), "vent after fault   %.2f ms\n", vent_after_fault_ms);
    s += buf;
  }
  return s;
}

RigLoop::RigLoop(io::Transport& link, const RigLoopConfig& cfg, LogWriter& log, LoopClock* clock)
    : link_(link),
      cfg_(cfg),
      log_(log),
      clock_(clock != nullptr ? clock : &monotonic_),
      watchdog_(static_cast<std::int64_t>(cfg.watchdog_s * 1e9)),
      admission_(0, 0) {
  for (int i = 0; i < 2; ++i) io::validate(cfg_.segment[i], "segment[" + std::to_string(i + 1) + "]");
  if (!(cfg_.rate_hz > 0 && cfg_.rate_hz <= 10000)) throw std::invalid_argument("loop.rate_hz: must be in (0, 10000]");
  if (!(cfg_.watchdog_s > 0)) throw std::invalid_argument("safety.watchdog_ms: must be > 0");
  if (!(cfg_.rate_limit_bar_per_s > 0)) throw std::invalid_argument("safety.rate_limit_bar_per_s: must be > 0");
  if (cfg_.max_out_of_sequence < 0) throw std::invalid_argument("safety.max_out_of_sequence: must be >= 0");
}

bool RigLoop::setFault(Fault f, std::int64_t t, const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(why_, sizeof(why_), fmt, args);
  va_end(args);
  fault_ns_ = t;
  summary_.fault = f;
  summary_.fault_message = why_;  // the run ends here: allocating is fine now
  return false;
}

// A link still full of commands the board has not read refuses the Vent for a while (a
// board reading more slowly than the host wrote): it is offered again between reads of the
// board's frames for up to 1 s, and three copies go out once there is room.
void RigLoop::vent() {
  io::ValveCommand zero;
  zero.channels = board_valves_;
  for (int i = 0; i < segments_; ++i) zero.valve[cfg_.segment[i].valve.channel] = cfg_.segment[i].valve.toCounts(0.0);
  const std::int64_t give_up = clock_->nowNs() + 1000000000;
  std::int64_t until = give_up;  // then 100 ms after the first copy, for the board's vented frame
  int copies = 0;
  io::Message m;
  try {
    while (!summary_.vent_confirmed && clock_->nowNs() < until) {
      while (copies < 3 && link_.send(io::Message{tx_seq_++, io::Vent{}})) {
        // before a completed handshake no valve command is ever sent, not even a zero one
        if (handshake_done_) link_.send(io::Message{tx_seq_++, zero});
        if (++copies == 1) {
          summary_.vent_sent = true;
          if (fault_ns_ != 0) summary_.vent_after_fault_ms = (clock_->nowNs() - fault_ns_) / 1e6;
          until = clock_->nowNs() + 100000000;
        }
      }
      if (link_.receive(m, std::chrono::milliseconds(5)) != io::RecvStatus::Message) continue;
      if (const auto* f = std::get_if<io::SensorFrame>(&m.payload))
        summary_.vent_confirmed = (f->status & io::kValvesVented) != 0;
    }
  } catch (const io::TransportError&) {
    // the link is gone: nothing more can be done from here; the board's own command
    // watchdog vents (docs/rig.md)
  }
}

bool RigLoop::handshake(const std::atomic<bool>& stop) {
  const std::int64_t t_end = clock_->nowNs() + static_cast<std::int64_t>(cfg_.handshake_timeout_s * 1e9);
  std::int64_t next_hello = 0;
  io::Message m;
  while (clock_->nowNs() < t_end) {
    if (stop.load()) return false;
    if (clock_->nowNs() >= next_hello) {
      link_.send(io::Message{tx_seq_++, io::Hello{}});
      next_hello = clock_->nowNs() + 50000000;  // repeat every 50 ms: the first may be lost
    }
    // 1 ms slices (and a signal ends a wait at once): a SIGINT is acted on within ~1 ms
    const io::RecvStatus r = link_.receive(m, std::chrono::milliseconds(1));
    if (r == io::RecvStatus::ForeignVersion)
      throw io::VersionMismatch(io::kProtocolVersion, link_.stats().last_foreign_version);
    if (r != io::RecvStatus::Message) continue;
    if (const auto* a = std::get_if<io::HelloAck>(&m.payload)) {
      if (a->version != io::kProtocolVersion) throw io::VersionMismatch(io::kProtocolVersion, a->version);
      summary_.board = describeBoard(*a);
      checkBoardChannels(*a);
      board_rate_hz_ = a->sample_rate_hz;
      board_valves_ = a->n_valves;
      handshake_done_ = true;
      admission_ = FrameAdmission(0, 0);  // (bounds set when the loop starts)
      hello_ack_seq_ = m.seq;
      return true;
    }
    if (const auto* e = std::get_if<io::ErrorReport>(&m.payload))
      throw io::ProtocolError("board reported error " + std::to_string(e->code) + " during the handshake");
  }
  throw io::ProtocolError("no handshake answer (HelloAck) from " + link_.describe() + " within " +
                          std::to_string(cfg_.handshake_timeout_s) + " s");
}

std::string RigLoop::describeBoard(const io::HelloAck& a) {
  const std::string_view target = a.targetName();
  return (target.empty() ? std::string("(unnamed)") : std::string(target)) + " (protocol v" +
         std::to_string(a.version) + ", " + std::to_string(a.n_flex) + " flex, " + std::to_string(a.n_pressure) +
         " pressure, " + std::to_string(a.n_valves) + " valve channels, " + std::to_string(a.sample_rate_hz) + " Hz)";
}

// Every segment of the run must read and drive channels the board has: a board with fewer
// channels than the configuration expects (another board, or one set up for fewer fingers)
// would leave a segment unread and its chamber uncommanded.
void RigLoop::checkBoardChannels(const io::HelloAck& ack) const {
  const char* kinds[] = {"flex", "pressure", "valve"};
  const int have[] = {ack.n_flex, ack.n_pressure, ack.n_valves};
  for (int i = 0; i < segments_; ++i) {
    const io::SegmentCalibration& s = cfg_.segment[i];
    const int want[] = {s.flex.channel, s.pressure.channel, s.valve.channel};
    for (int k = 0; k < 3; ++k)
      if (want[k] >= have[k])
        throw io::ProtocolError("the board on " + link_.describe() + " serves " + std::to_string(have[k]) + " " +
                                kinds[k] + " channels (0.." + std::to_string(have[k] - 1) + "), segment " +
                                std::to_string(i + 1) + " is configured on " + kinds[k] + " channel " +
                                std::to_string(want[k]) + ": connect a board with at least " +
                                std::to_string(want[k] + 1) + " " + kinds[k] +
                                " channels or fix [[segment]] " + kinds[k] + "_channel");
  }
}

unsigned RigLoop::provides() const {
  return kSignalAngles | kSignalPressures | (tips_ != nullptr ? unsigned(kSignalTip) : 0u);
}

namespace {
const char* spaceName(LogSpace s) {
  return s == LogSpace::Tip ? "fingertip" : s == LogSpace::Joint ? "joint-space" : "gripper";
}
const char* spaceEnum(LogSpace s) { return s == LogSpace::Tip ? "Tip" : s == LogSpace::Joint ? "Joint" : "Gripper"; }

// n segments on one board (per_finger to a finger): each must be a valid calibration, and no
// two may share a sensor or a valve (a copied [[segment]] table would otherwise read one
// finger twice and leave another uncommanded, silently).
void checkChannels(const io::SegmentCalibration* seg, int n, int per_finger, const char* run) {
  for (int i = 0; i < n; ++i) io::validate(seg[i], "segment[" + std::to_string(i + 1) + "]");
  const char* kinds[] = {"flex", "pressure", "valve"};
  auto where = [per_finger](int i) {
    return "finger " + std::to_string(i / per_finger + 1) + " segment " + std::to_string(i % per_finger + 1);
  };
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        auto ch = [k](const io::SegmentCalibration& s) {
          return k == 0 ? s.flex.channel : k == 1 ? s.pressure.channel : s.valve.channel;
        };
        if (ch(seg[i]) == ch(seg[j]))
          throw std::invalid_argument(std::string(run) + ": segments " + std::to_string(i + 1) + " and " +
                                      std::to_string(j + 1) + " (" + where(i) + ", " + where(j) + ") share " +
                                      kinds[k] + " channel " + std::to_string(ch(seg[i])));
      }
}
}  // namespace

// Before anything is sent: segments that share a channel would read one finger twice, a log
// opened for another run would mislabel its columns, a controller that reads what the rig
// does not provide would run blind, and a tip source of other fingers would hand one finger
// another's tip.
void RigLoop::checkRun(const std::string& name, unsigned reads, int signals, record::Space space, int fingers,
                       int segments) const {
  if (fingers < 1 || segments % fingers != 0 || segments > RigLoopConfig::kMaxSegments)
    throw std::invalid_argument("controller '" + name + "' drives " + std::to_string(segments) +
                                " segments, which is not " + std::to_string(fingers) + " finger(s) of up to " +
                                std::to_string(RigLoopConfig::kMaxSegments) + " segments in all");
  checkChannels(cfg_.segment, segments, segments / fingers,
                space == LogSpace::Gripper ? "gripper" : fingers > 1 ? "hand" : "finger");
  const record::Layout& l = log_.layout();
  if (l.space != space)
    throw std::invalid_argument(std::string("the log was opened for a ") + spaceName(l.space) + " run, controller '" +
                                name + "' is a " + spaceName(space) + " one: open the LogWriter with LogSpace::" +
                                spaceEnum(space));
  if (l.fingers != fingers || l.fingers * l.segments != segments)
    throw std::invalid_argument("the log was opened for " + std::to_string(l.fingers) + " x " +
                                std::to_string(l.segments) + " segments, controller '" + name + "' drives " +
                                std::to_string(fingers) + " x " + std::to_string(segments / fingers) +
                                ": open the LogWriter with rt::rigLayout() or the run's record::Layout");
  if (signals != log_.signalCount())
    throw std::invalid_argument("the log was opened for " + std::to_string(log_.signalCount()) +
                                " controller signals, controller '" + name + "' has " + std::to_string(signals) +
                                ": open the LogWriter with controller.signals().names()");
  requireSignals(provides(), reads, name);
  if (tips_ != nullptr && tips_->fingers() != fingers)
    throw std::invalid_argument("the tip source serves " + std::to_string(tips_->fingers()) + " finger(s), the run of '" +
                                name + "' has " + std::to_string(fingers) +
                                ": serve one tip per finger (io::TipReceiver(bind, first, K)) or none");
}

template <int N, class Reference>
void RigLoop::run(ControllerForT<N, Reference>& controller,
                  const typename NotDeduced<ReferenceFnT<N, Reference>>::type& reference, const RunOptions& options) {
  using Traits = ReferenceTraits<Reference>;
  const int declared = controller.fingers(), n = controller.n();
  const int fingers = options.fingers == 0 ? declared : options.fingers;
  if (fingers != declared)
    throw std::invalid_argument("controller '" + controller.name() + "' drives " + std::to_string(declared) +
                                " finger(s) (" + std::to_string(n) + " segments), not the " + std::to_string(fingers) +
                                " of the run (RunOptions::fingers)");
  checkRun(controller.name(), controller.reads(), controller.signals().size(), Traits::space, fingers, n);
  // A gripper run takes over a grasp in hand: venting to 0 bar and ramping up again at the
  // slope limit would drop the object, so its commands start from the chambers' pressures.
  const bool take_over = Traits::space == record::Space::Gripper;
  LoopPeriodT<N, Reference> period(controller, reference, cfg_.segment, cfg_.rate_limit_bar_per_s, take_over,
                                   n / fingers);
  static const std::atomic<bool> kNever{false};
  runPeriods(period, fingers, options.duration_s, options.stop != nullptr ? *options.stop : kNever);
}

// The controllers the loop serves (rig_loop.hpp).
template void RigLoop::run(ControllerForT<2, JointReferenceT<2>>&, const ReferenceFnT<2, JointReferenceT<2>>&,
                           const RunOptions&);
template void RigLoop::run(ControllerForT<2, TipReference>&, const ReferenceFnT<2, TipReference>&, const RunOptions&);
template void RigLoop::run(ControllerForT<4, GripperReference>&, const ReferenceFnT<4, GripperReference>&,
                           const RunOptions&);
template void RigLoop::run(ControllerForT<Dynamic, JointReferenceT<Dynamic>>&,
                           const ReferenceFnT<Dynamic, JointReferenceT<Dynamic>>&, const RunOptions&);

void RigLoop::runPeriods(LoopPeriod& period, int fingers, double duration_s, const std::atomic<bool>& stop) {
  period_ = &period;
  segments_ = period.segments();
  fingers_ = fingers;
  summary_ = RunSummary{};
  fault_ns_ = 0;
  handshake_done_ = false;
  try {
    if (handshake(stop)) loop(duration_s, stop);
  } catch (const io::VersionMismatch& e) {
    summary_.fault = Fault::Version;
    summary_.fault_message = std::string(e.what()) + "; refusing to start";
    vent();
    finishSummary();
    period_ = nullptr;
    throw;
  } catch (const io::ProtocolError& e) {
    summary_.fault = Fault::Protocol;
    summary_.fault_message = e.what();
    vent();
    finishSummary();
    period_ = nullptr;
    throw;
  } catch (const io::TransportError& e) {
    summary_.fault = Fault::Transport;
    summary_.fault_message = e.what();
    vent();
    finishSummary();
    period_ = nullptr;
    throw;
  } catch (...) {
    summary_.fault_message = "unexpected exception";
    vent();
    finishSummary();
    period_ = nullptr;
    throw;
  }
  vent();
  finishSummary();
  period_ = nullptr;
  switch (summary_.fault) {
    case Fault::Watchdog: throw io::WatchdogTimeout(summary_.fault_message);
    case Fault::Sensor: throw io::SensorFault(summary_.fault_message);
    case Fault::Reference: throw ReferenceFault(summary_.fault_message);
    case Fault::TipStale: throw TipStale(summary_.fault_message);
    case Fault::Protocol: throw io::ProtocolError(summary_.fault_message);
    case Fault::Version: throw io::VersionMismatch(io::kProtocolVersion, link_.stats().last_foreign_version);
    default: break;
  }
}

void RigLoop::finishSummary() {
  log_.close();
  const io::LinkStats ls = link_.stats();
  summary_.frames_rejected = ls.frames_rejected;
  summary_.version_mismatches = ls.version_mismatches;
  summary_.tx_dropped = ls.tx_dropped;
  summary_.admission = admission_.counts();
  summary_.frames_lost = summary_.admission.lost;
  summary_.periods = timing_.count();
  summary_.overruns = timing_.overruns();
  summary_.jitter_median_ns = timing_.quantileNs(0.5);
  summary_.jitter_p99_ns = timing_.quantileNs(0.99);
  summary_.jitter_max_ns = timing_.maxNs();
  summary_.log_rows = log_.written();
  summary_.log_dropped = log_.dropped();
  summary_.commands_clamped = period_->clampedCount();
  summary_.tip_source = tips_ != nullptr;
  if (tips_ != nullptr) summary_.tip = tips_->counts();
}

// 2b. The tip stream (with a tip source): drain every pending datagram, then the tip
// watchdog on host time, over every finger of the run. The age of a finger's newest VALID tip
// is now minus its capture time, both CLOCK_MONOTONIC microseconds (the tracker shares the
// host's clock); before its first valid tip it counts from the loop's start. The oldest
// finger's tip older than tip_max_age_s makes the period stale: vent ends the run, hold keeps
// the controller's last output (tip_ok false: not stepped).
bool RigLoop::readTip(std::int64_t wake, bool& tip_ok) {
  tip_ok = true;
  if (tips_ == nullptr) return true;
  const std::int64_t now_us = wake / 1000;
  tips_->poll(now_us);
  int oldest = 0;
  double age_s = -1.0;
  for (int f = 0; f < fingers_; ++f) {
    const std::int64_t since_us =
        tips_->hasValid(f) ? static_cast<std::int64_t>(tips_->newestValid(f).capture_time_us) : t_start_ / 1000;
    const double a = (now_us - since_us) * 1e-6;
    if (a > age_s) age_s = a, oldest = f;
  }
  if (age_s * 1e3 > summary_.tip_age_max_ms) summary_.tip_age_max_ms = age_s * 1e3;
  if (age_s <= cfg_.tip_max_age_s) return true;
  tip_ok = false;
  ++summary_.tip_stale_periods;
  if (cfg_.tip_on_stale == RigLoopConfig::TipStaleReaction::Hold) return true;
  char finger[32] = "";
  if (fingers_ > 1) std::snprintf(finger, sizeof(finger), "finger %d: ", oldest + 1);
  return setFault(Fault::TipStale, wake, "%sno valid tip for %.1f ms (tip.max_age_ms %.1f)%s", finger, age_s * 1e3,
                  cfg_.tip_max_age_s * 1e3, tips_->hasValid(oldest) ? "" : ": none received since the start");
}

// Each finger's newest tip (valid or not) into the measurement, its capture time on the
// measurement clock: m.t minus the tip's age on the host clock (the frame just read is less
// than a period old, so m.t stands for "now"). That mapping is made once per camera frame, in
// the period it first arrives, and kept while the frame stays the newest: m.t (the board's
// sample instant) and the wake-up are not a fixed distance apart on a real host, so mapping
// it again every period moved the same frame's time by the wake jitter, and a fingertip
// controller takes a sample whose time changed as a new one (TipEstimatorT::record): over the
// pty the load observer took each frame ~13 times (docs/control.md, "Load rejection over the
// pty rig").
void RigLoop::takeTips(std::int64_t wake) {
  for (int f = 0; f < fingers_; ++f) {
    if (!tips_->hasSample(f)) continue;
    const io::TipSample& s = tips_->newest(f);
    TipSample& m = m_.tips[std::size_t(f)];
    if (tip_taken_[std::size_t(f)] && m.seq == s.seq) continue;  // this frame's time is set
    tip_taken_[std::size_t(f)] = true;
    m.t = m_.t - (wake / 1000 - static_cast<std::int64_t>(s.capture_time_us)) * 1e-6;
    m.x = Vec2(s.x, s.y);
    m.valid = s.valid();
    m.seq = s.seq;
  }
}

// 1. Everything the board sent since the last period, each message judged by admission;
// the newest admitted sensor frame wins.
bool RigLoop::readBoard(std::int64_t wake, bool& fresh) {
  fresh = false;
  for (;;) {
    const io::RecvStatus r = link_.receive(msg_, std::chrono::nanoseconds(0));
    if (r == io::RecvStatus::Timeout) return true;
    if (r == io::RecvStatus::ForeignVersion)
      return setFault(Fault::Version, wake, "CRC-valid frame of protocol version %d during the run (softgrip-rig speaks v%d)",
                      link_.stats().last_foreign_version, io::kProtocolVersion);
    if (const auto* f = std::get_if<io::SensorFrame>(&msg_.payload)) {
      if (admission_.sensorFrame(msg_.seq, f->board_time_us, (f->status & io::kAdcOverrun) != 0) ==
          Admission::Admitted) {
        frame_ = *f;
        frame_seq_ = msg_.seq;
        fresh = true;
        ++summary_.frames_ok;
      }
    } else {
      admission_.message(msg_.seq);  // heartbeats and errors share the board's one counter
      if (const auto* e = std::get_if<io::ErrorReport>(&msg_.payload))
        return setFault(Fault::Protocol, wake, "board reported error code %u detail %u", e->code, e->detail);
    }
    const AdmissionCounts& n = admission_.counts();
    if (n.outOfSequence() > static_cast<std::uint64_t>(cfg_.max_out_of_sequence))
      return setFault(Fault::Protocol, wake,
                      "%llu board messages out of sequence (duplicate %llu, reordered %llu, replayed %llu, "
                      "board time not advancing %llu, board time jump %llu): more than safety.max_out_of_sequence = %d",
                      static_cast<unsigned long long>(n.outOfSequence()), static_cast<unsigned long long>(n.duplicates),
                      static_cast<unsigned long long>(n.reordered), static_cast<unsigned long long>(n.replayed),
                      static_cast<unsigned long long>(n.time_not_advancing),
                      static_cast<unsigned long long>(n.time_jumps), cfg_.max_out_of_sequence);
  }
}

// 3. Calibrate the new frame and judge it.
bool RigLoop::judgeReading(std::int64_t now) {
  if ((frame_.status & io::kValvesVented) && controller_started_)
    // The board vented on its own (its command watchdog fired: our commands stopped
    // reaching it). Commanding on would be blind: stop.
    return setFault(Fault::Protocol, now, "the board reports it vented on its own (its command watchdog fired)");
  const io::SegmentCalibration* seg = cfg_.segment;
  for (int i = 0; i < segments_; ++i) {
    // (the board announced enough channels at the handshake; each frame must carry them too)
    const int need = std::max(seg[i].flex.channel, seg[i].pressure.channel) + 1;
    if (frame_.channels < need)
      return setFault(Fault::Protocol, now, "sensor frame carries %d channels, segment %d reads channel %d",
                      frame_.channels, i + 1, need - 1);
    m_.q[i] = seg[i].flex.toUnits(frame_.flex[seg[i].flex.channel]);
    m_.p[i] = seg[i].pressure.toUnits(frame_.pressure[seg[i].pressure.channel]);
  }
  char why[200];
  const bool in_range = period_->readingOk(m_, why, sizeof(why));
  if (frame_.status & io::kReadingInvalid)  // (the board sends a failed reading as full scale: say which, if it shows)
    return setFault(Fault::Sensor, now, "board flagged a reading invalid (non-finite sensor value)%s%s",
                    in_range ? "" : ": ", in_range ? "" : why);
  if (!in_range) return setFault(Fault::Sensor, now, "%s", why);
  return true;
}

// 4. The controller runs on the sensor's time base: once per admitted frame, with dt the
// board time since the frame it last stepped on (its sampling interval; admission keeps it
// at least half a board period). A dt beyond the watchdog (the host stalled longer than it
// tolerates a silent board) is not stepped on: its output is held and the next frame steps
// from this one. Times are microsecond stamps / 1e6: the correctly rounded seconds, as the
// simulator's k / rate, so that both runners give bit-identical runs. True: step on it.
bool RigLoop::frameTiming(std::int64_t wake, double& dt) {
  dt = period_ns_ / 1e9;
  if (!controller_started_) {
    period_->start(m_);
    controller_started_ = true;
    board_t0_us_ = frame_.board_time_us;
    last_command_ns_ = wake - period_ns_;  // the first command may move one period's worth
  } else {
    const std::int64_t advance_us = static_cast<std::int32_t>(frame_.board_time_us - stepped_board_us_);
    dt = advance_us / 1e6;
    if (advance_us * 1000 > watchdog_.timeoutNs()) {
      ++summary_.controller_dt_refused;
      stepped_board_us_ = frame_.board_time_us;
      return false;
    }
  }
  stepped_board_us_ = frame_.board_time_us;
  m_.t = static_cast<std::uint32_t>(frame_.board_time_us - board_t0_us_) / 1e6;
  if (tips_ != nullptr) takeTips(wake);
  return true;
}

// 5. One control period (ControlPeriodT, as in simulation) and the valve command, every
// period: the supervisor moves the command towards the controller's newest output (clamped
// to [0, p_max]) by at most the slope limit times the host time since the last command went
// out (at most the watchdog), so consecutive commands never differ by more than the limit
// allows on the host's clock, whatever the board's frames say and whether or not this period
// brought a new frame. It is re-sent in periods without a new frame (which keeps the board's
// own command watchdog fed).
bool RigLoop::commandPeriod(bool step, double dt, std::int64_t wake) {
  const std::int64_t since = std::min(wake - last_command_ns_, watchdog_.timeoutNs());
  const bool ok = period_->step(step, m_, m_.t, dt, since / 1e9);  // (/ 1e9: correctly rounded)
  last_command_ns_ = wake;
  if (!ok) {
    // A non-finite reference is the reference generator's fault, not the rig's.
    const ControllerFault why = period_->fault();
    return setFault(why == ControllerFault::NonFiniteReference ? Fault::Reference : Fault::Sensor,
                    clock_->nowNs(), "controller reported fault: %s", toString(why));
  }
  io::ValveCommand cmd;
  cmd.channels = board_valves_;
  const io::SegmentCalibration* seg = cfg_.segment;
  for (int i = 0; i < segments_; ++i) cmd.valve[seg[i].valve.channel] = seg[i].valve.toCounts(period_->command(i));
  link_.send(io::Message{tx_seq_++, cmd});
  return true;
}

// 6. Log row (lock-free; the logging thread writes it).
void RigLoop::logPeriod(std::int64_t wake, std::int64_t done) {
  row_.t = (wake - t_start_) * 1e-9;
  for (int i = 0; i < segments_; ++i) {
    row_.p_cmd[i] = period_->command(i);
    row_.p[i] = m_.p[i];
    row_.q[i] = m_.q[i];
  }
  period_->logReference(row_);
  row_.fault = static_cast<std::int32_t>(period_->fault());
  if (tips_ != nullptr)
    for (int f = 0; f < fingers_; ++f) {
      const TipSample& s = m_.tips[std::size_t(f)];
      row_.tip_t[f] = s.t;
      row_.tip_valid[f] = s.valid ? 1 : 0;
      row_.tip_seq[f] = s.seq;
      row_.tip_x[f] = s.valid ? s.x[0] : 0.0;  // (NaN in an invalid tip; the record has none)
      row_.tip_y[f] = s.valid ? s.x[1] : 0.0;
    }
  row_.latency_us = (wake - deadline_) / 1e3;
  row_.exec_us = (done - wake) / 1e3;
  row_.frame_age_us = (wake - last_frame_ns_) / 1e3;
  row_.board_time_us = frame_.board_time_us;
  row_.seq = frame_seq_;
  row_.overrun = 0;
  copySignals(period_->signals(), row_);  // after the last step (held when stale)
  if (done - wake > summary_.exec_max_ns) summary_.exec_max_ns = done - wake;
}

// 7. Next absolute deadline; a period that ends past it is an overrun, and deadlines
// already missed are skipped rather than run back to back.
void RigLoop::nextDeadline(std::int64_t done) {
  deadline_ += period_ns_;
  if (done > deadline_) {
    timing_.addOverrun();
    row_.overrun = 1;
    while (deadline_ < done) {
      deadline_ += period_ns_;
      ++summary_.periods_skipped;
    }
  }
}

void RigLoop::loop(double duration_s, const std::atomic<bool>& stop) {
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / cfg_.rate_hz));
  // Duration is wall time: deadlines skipped after an overrun do not extend the run.
  const std::int64_t n_periods = duration_s > 0 ? static_cast<std::int64_t>(std::llround(duration_s * cfg_.rate_hz)) : -1;
  // Admission: a frame's board time must advance by at least half a board sample period and
  // at most the watchdog. The board's own sequence starts with its HelloAck.
  const double board_rate = board_rate_hz_ > 0 ? board_rate_hz_ : cfg_.rate_hz;
  admission_ = FrameAdmission(static_cast<std::uint32_t>(0.5e6 / board_rate),
                              static_cast<std::uint32_t>(cfg_.watchdog_s * 1e6));
  admission_.message(hello_ack_seq_);
  m_.q.setZero();
  m_.p.setZero();
  m_.dq.setZero();
  m_.has_dq = false;  // the controllers filter their own velocity from q
  m_.tips.fill(TipSample{});
  tip_taken_.fill(false);
  have_frame_ = controller_started_ = false;
  frame_ = io::SensorFrame{};
  frame_seq_ = 0;

  // Wait for the first sensor frame (the board starts streaming after the handshake) so the
  // controller is reset from a real measurement; the watchdog covers this wait too.
  t_start_ = clock_->nowNs();
  watchdog_.arm(t_start_);
  deadline_ = t_start_;
  last_frame_ns_ = t_start_;
  for (;;) {
    if (stop.load(std::memory_order_relaxed)) break;
    if (n_periods >= 0 && deadline_ - t_start_ >= n_periods * period_ns_) break;
    clock_->sleepUntilNs(deadline_);
    const std::int64_t wake = clock_->nowNs();
    timing_.addLatency(wake - deadline_);

    bool fresh = false;
    if (!readBoard(wake, fresh)) break;
    if (fresh) {
      watchdog_.feed(wake);
      last_frame_ns_ = wake;
      have_frame_ = true;
    } else {
      ++summary_.stale_periods;
    }
    // 2. Watchdog, on host time: no admitted frame for too long -> vent.
    if (watchdog_.expired(wake)) {
      setFault(Fault::Watchdog, wake, "no valid sensor frame for %.3f ms (watchdog %.1f ms)",
               watchdog_.sinceLastFeed(wake) / 1e6, cfg_.watchdog_s * 1e3);
      break;
    }
    if (!have_frame_) {  // still waiting for the first frame: no command yet
      deadline_ += period_ns_;
      continue;
    }
    if (fresh && !judgeReading(clock_->nowNs())) break;
    bool tip_ok = true;
    if (!readTip(wake, tip_ok)) break;
    double dt = 0.0;
    const bool step = fresh && frameTiming(wake, dt) && tip_ok;
    if (!commandPeriod(step, dt, wake)) break;
    const std::int64_t done = clock_->nowNs();
    logPeriod(wake, done);
    nextDeadline(done);
    log_.push(row_);
  }
}

}  // namespace softgrip::rt
