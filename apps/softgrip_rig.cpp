// softgrip-rig: runs a bending-angle or fingertip controller on the rig at 1 kHz (docs/rig.md).
//   softgrip-rig --config rig.toml [--controller adaptive|pid|constant|cartesian-adaptive|cartesian-fl] [--reference REF]
//                [--duration S] [--log run.csv] [--device PATH] [--realtime MODE] [--offline]
//                [--params identified.json]
//   softgrip-rig --config gripper.toml --gripper [--reference thesis-7|sine:...] [--duration S] [--log run.csv] ...
// Exit codes: 0 normal end or SIGINT/SIGTERM, 2 bad config/arguments, 3 TransportError,
// 4 ProtocolError, 5 VersionMismatch, 6 WatchdogTimeout, 7 SensorFault, 8 RealtimeError,
// 9 ReferenceFault, 10 TipStale (apps/exit_code.hpp).
// Every exit after the link was opened vents every chamber first.
#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

#include "exit_code.hpp"
#include "gripper_setup.hpp"
#include "hand_setup.hpp"
#include "rig_config.hpp"
#include "rig_setup.hpp"
#include "softgrip/control/closed_loop.hpp"
#include "softgrip/control/grasp_loop.hpp"
#include "softgrip/control/sequenced_grasp_reference.hpp"
#include "softgrip/plant/gripper_rig.hpp"
#include "softgrip/rt/supervisor.hpp"
#include "softgrip/io/errors.hpp"
#include "softgrip/io/messages.hpp"
#include "softgrip/io/serial_transport.hpp"
#include "softgrip/io/socketcan_transport.hpp"
#include "softgrip/io/tip_receiver.hpp"
#include "softgrip/rt/errors.hpp"
#include "softgrip/rt/realtime.hpp"
#include "softgrip/rt/record_publisher.hpp"

using namespace softgrip;
using apps::ExitCode;

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

const char* kUsage =
    "usage: softgrip-rig --config rig.toml [--controller adaptive|pid|constant|cartesian-adaptive|cartesian-fl]\n"
    "                    [--reference REF]\n"
    "                    [--duration S] [--log run.csv] [--device PATH] [--realtime enforce|try|ignore]\n"
    "                    [--offline] [--params identified.json] [--gripper | --hand] [--publish HOST:PORT]\n"
    "       softgrip-rig --config rig.toml --check   (reads the config, prints its calibration, runs nothing)\n"
    "       softgrip-rig --version   (prints 'softgrip-rig VERSION (wire protocol vN)')\n"
    "REF: config (default), hold, free, constrained, pid, sine:OFFSET,AMPLITUDE,OMEGA[,PHASE2]\n"
    "     for a cartesian controller: config (tip.reference), reachable, thesis-6, ellipse:CX,CY,AX,AY,OMEGA,\n"
    "     csv:PATH (columns t, x, y)\n"
    "     (the tip comes from [tip] source = \"udp\"; docs/rig.md \"Tip source\")\n"
    "--offline runs the same controller against the in-process virtual rig (no link, no real\n"
    "time) and writes the same log; see docs/rig.md.\n"
    "--params starts the controllers from an identification result (softgrip identify --out).\n"
    "--hand runs the hand of [hand]: hand.controller on each of its K fingers (finger 1 on [[segment]],\n"
    "     fingers 2..K on [[hand.segment]]), each following [reference]; with --offline, its twin.\n"
    "--gripper runs the two-finger gripper of [gripper] (gripper.controller, both fingers on the\n"
    "     board: [[segment]] finger 1, [[gripper.segment]] finger 2); REF: config (gripper.reference),\n"
    "     thesis-7, sine:CX,CY,AX,AY,OMEGA,EX,EY (x_L = C + A sin(OMEGA t), x_E = E; m, rad/s).\n"
    "--publish sends the record's rows as UDP datagrams to HOST:PORT (numeric IPv4) for `softgrip view`,\n"
    "     from the log thread: never from the control thread, dropped (and counted) when refused.\n";

#ifndef SOFTGRIP_VERSION
#error "SOFTGRIP_VERSION (the CMake project version) must be defined by the build (apps/CMakeLists.txt)"
#endif

int fail(ExitCode code, const char* kind, const std::string& msg) {
  std::fprintf(stderr, "softgrip-rig: %s: %s\n", kind, msg.c_str());
  return static_cast<int>(code);
}

// Period k of an offline run as the rig's log row: what the controller saw and commanded,
// the reference, the fault and the controller's signals, on the simulated board's clock.
rt::LogRow offlineRow(Eigen::Index k, const Eigen::VectorXd& t, const Eigen::MatrixXd& q, const Eigen::MatrixXd& p,
                      const Eigen::MatrixXd& p_cmd, const Eigen::MatrixXd& reference, const Eigen::VectorXi& fault,
                      const Eigen::MatrixXd& signals) {
  rt::LogRow row;
  row.t = t[k];
  for (Eigen::Index i = 0; i < q.cols(); ++i) row.p_cmd[i] = p_cmd(k, i), row.p[i] = p(k, i), row.q[i] = q(k, i);
  for (Eigen::Index j = 0; j < reference.cols(); ++j) row.reference[j] = reference(k, j);
  row.fault = fault[k];
  row.seq = static_cast<std::uint16_t>(k);
  row.board_time_us = static_cast<std::uint32_t>(std::llround(t[k] * 1e6));  // the simulated board's clock
  for (Eigen::Index j = 0; j < signals.cols() && j < rt::kMaxLogSignals; ++j) row.signal[j] = signals(k, j);
  return row;
}

// The camera tips of an offline period (the simulator's tip channels, detail::tipChannelNames)
// into its log row, as the rig's loop fills them from the tip source.
void offlineTips(const Eigen::Ref<const Eigen::RowVectorXd>& tips, int fingers, rt::LogRow& row) {
  for (int f = 0; f < fingers; ++f) {
    const bool valid = tips[3 * fingers + f] != 0.0;
    row.tip_t[f] = tips[f];
    row.tip_x[f] = valid ? tips[fingers + f] : 0.0;  // (NaN in an invalid tip; the record has none)
    row.tip_y[f] = valid ? tips[2 * fingers + f] : 0.0;
    row.tip_valid[f] = valid ? 1 : 0;
    row.tip_seq[f] = static_cast<std::uint32_t>(tips[4 * fingers + f]);
  }
}

// The gripper's offline twin: the grasp simulator with the rig's signal path and the take-over
// of the gripper run (its commands start from the measured chambers), on the virtual gripper
// softgrip-virtual-rig --gripper emulates, from the same start (apps::gripperStart).
int runOfflineGripper(const apps::RigConfig& cfg, GripperControllerT& ctrl, const GraspReferenceGenerator& ref,
                      double duration, const std::string& log_path, int delay, rt::RecordSettings settings) {
  GripperRig rig(FingerModelT<2>::thesis(), FingerModelT<2>::thesis(), apps::gripperRigConfig(cfg));
  const apps::GripperStart start = apps::gripperStart(cfg, rig.config());
  rt::SupervisorT<4> sup(cfg.loop.segment, cfg.loop.rate_limit_bar_per_s);
  GraspLoopOptions path = apps::rigSignalPathOf<4, GripperReference>(cfg.loop.segment, 4, sup, delay);
  path.take_over = true;
  settings.emplace_back("offline_delay", std::to_string(delay));
  record::Layout layout = rt::rigLayout(rt::LogSpace::Gripper, ctrl.signals().names());
  if (cfg.tip.source != "none") layout.groups |= record::kTipSample;  // both cameras' tips, as the rig's log
  rt::LogWriter w(log_path, layout, settings);
  const GraspLog log = simulateGrasp(rig, ctrl, ref, duration > 0 ? duration : 5.0, start.q0,
                                     start.pressurised ? &start.p0 : nullptr, path);
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    rt::LogRow row = offlineRow(k, log.t, log.q_meas, log.p_meas, log.p_cmd, log.reference, log.fault, log.signals);
    if (log.measurement.cols() > 0) offlineTips(log.measurement.row(k), 2, row);
    while (!w.push(row)) {
    }
  }
  w.close();
  char verdict[64];
  std::snprintf(verdict, sizeof verdict, "dropped at %.3f s", log.drop_time);
  std::printf("offline run: %lld periods of %s written to %s; object %s\n", static_cast<long long>(log.t.size()),
              ctrl.name().c_str(), log_path.empty() ? "(nowhere)" : log_path.c_str(),
              !log.object_enabled    ? "none"
              : log.dropped          ? verdict
              : rig.supportPresent() ? "held, on its support at the end"
                                     : "held");
  return 0;
}

// A hand's offline twin: the closed-loop simulator on the virtual hand softgrip-virtual-rig
// --hand emulates, with the rig's signal path for its 2K segments.
int runOfflineHand(const apps::RigConfig& cfg, FingerwiseControllerT<2>& ctrl, const ReferenceGeneratorT<Dynamic>& ref,
                   double duration, const std::string& log_path, int delay, rt::RecordSettings settings) {
  const int n = 2 * cfg.hand.fingers;
  HandRigT<2> rig(apps::virtualHandModel(cfg), apps::virtualHandConfig(cfg));
  rt::SupervisorT<Dynamic> sup(cfg.loop.segment, cfg.loop.rate_limit_bar_per_s, n, 2);
  const ClosedLoopOptionsT<Dynamic> path = apps::rigSignalPathOf<Dynamic>(cfg.loop.segment, n, sup, delay);
  settings.emplace_back("offline_delay", std::to_string(delay));
  rt::LogWriter w(log_path, record::Layout{cfg.hand.fingers, 2, record::Space::Joint, record::kRigTiming, ctrl.signals().names()},
                  settings);
  const ClosedLoopLog log =
      simulateClosedLoop<Dynamic>(rig, ctrl, ref, duration > 0 ? duration : 5.0, apps::virtualHandStart(cfg), path);
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    const rt::LogRow row = offlineRow(k, log.t, log.q_meas, log.p_meas, log.p_cmd, log.reference, log.fault, log.signals);
    while (!w.push(row)) {
    }
  }
  w.close();
  std::printf("offline run: %lld periods of a %d-finger hand (%s) written to %s\n", static_cast<long long>(log.t.size()),
              cfg.hand.fingers, ctrl.name().c_str(), log_path.empty() ? "(nowhere)" : log_path.c_str());
  return 0;
}

// The offline twin of a run: the same controller, reference, supervisor and calibration
// against VirtualRig2 in-process, without the link and without real time: the closed-loop
// simulator with the rig's signal path. Readings pass through the calibration's counts,
// commands through the supervisor and the valve counts, and a command reaches the plant
// `delay` periods after the sample it came from (0: within the same board period, the common
// case on the pty; 1: the next one).
// A fingertip controller runs with the virtual rig's camera on (its [virtual_rig.camera]
// settings) in place of the UDP tip stream.
template <class Reference, class Generator>
int runOffline(const apps::RigConfig& cfg, ControllerForT<2, Reference>& ctrl, const Generator& ref,
               double duration, const std::string& log_path, int delay, rt::RecordSettings settings) {
  constexpr bool tip = std::is_same_v<Reference, TipReference>;
  VirtualRigConfig vc = apps::virtualRigConfig(cfg);
  if (tip) vc.camera.enabled = true;
  VirtualRig2 rig(apps::plantFinger(cfg), vc);
  rt::Supervisor sup(cfg.loop.segment, cfg.loop.rate_limit_bar_per_s);
  const ClosedLoopOptionsT<2, Reference> path = apps::rigSignalPath<Reference>(cfg.loop.segment, sup, delay);
  settings.emplace_back("offline_delay", std::to_string(delay));
  rt::LogWriter w(log_path, rt::rigLayout(tip ? rt::LogSpace::Tip : rt::LogSpace::Joint, ctrl.signals().names()),
                  settings);
  const ClosedLoopLog log = simulateClosedLoop<2>(rig, ctrl, ref, duration > 0 ? duration : 5.0, cfg.virtual_rig.q0, path);
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    rt::LogRow row = offlineRow(k, log.t, log.q_meas, log.p_meas, log.p_cmd, log.reference, log.fault, log.signals);
    if (tip && log.measurement.cols() >= 4) {  // tip_t, tip_x, tip_y, tip_valid (closed_loop.hpp)
      row.tip_t[0] = log.measurement(k, 0);
      row.tip_valid[0] = log.measurement(k, 3) != 0.0;
      row.tip_seq[0] = static_cast<std::uint32_t>(log.measurement(k, 4));
      row.tip_x[0] = row.tip_valid[0] ? log.measurement(k, 1) : 0.0;
      row.tip_y[0] = row.tip_valid[0] ? log.measurement(k, 2) : 0.0;
    }
    while (!w.push(row)) {
    }
  }
  w.close();
  std::printf("offline run: %lld periods of %s written to %s\n", static_cast<long long>(log.t.size()),
              ctrl.name().c_str(), log_path.empty() ? "(nowhere)" : log_path.c_str());
  return 0;
}
// --check: the config was read and every object of the run built; print the calibration of
// the [[segment]] finger, every number as the rig will use it (17 digits: it reads back to the
// bit), so a tool that wrote the config can see what the rig makes of it.
int printCheck(const apps::RigConfig& cfg) {
  for (int i = 0; i < 2; ++i) {
    const io::SegmentCalibration& s = cfg.loop.segment[i];
    std::printf("segment %d flex channel=%d offset_counts=%.17g rad_per_count=%.17g min=%.17g max=%.17g\n", i + 1,
                s.flex.channel, s.flex.offset_counts, s.flex.per_count, s.flex.min, s.flex.max);
    std::printf("segment %d pressure channel=%d offset_counts=%.17g bar_per_count=%.17g min=%.17g max=%.17g\n", i + 1,
                s.pressure.channel, s.pressure.offset_counts, s.pressure.per_count, s.pressure.min, s.pressure.max);
  }
  std::printf("config ok: %s\n", cfg.source.c_str());
  return 0;
}

// The command line. parseOptions returns -1 to go on, else the exit code (--help, --version,
// a bad argument).
struct Options {
  std::string config, controller_name, reference_arg = "config", log_path, device, realtime, params_path, publish;
  double duration = -1;
  bool offline = false, log_given = false, gripper = false, hand = false, check = false;
  int offline_delay = 0;
};

int parseOptions(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "softgrip-rig: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(static_cast<int>(ExitCode::ConfigError));
      }
      return argv[++i];
    };
    if (a == "--config") o.config = val();
    else if (a == "--controller") o.controller_name = val();
    else if (a == "--reference") o.reference_arg = val();
    else if (a == "--log") o.log_path = val(), o.log_given = true;
    else if (a == "--device") o.device = val();
    else if (a == "--realtime") o.realtime = val();
    else if (a == "--offline") o.offline = true;
    else if (a == "--check") o.check = true;
    else if (a == "--gripper") o.gripper = true;
    else if (a == "--hand") o.hand = true;
    else if (a == "--params") o.params_path = val();
    else if (a == "--publish") o.publish = val();
    else if (a == "--offline-delay") {
      const std::string v = val();
      if (v != "0" && v != "1")
        return fail(ExitCode::ConfigError, "bad argument", "--offline-delay must be 0 or 1 (periods), not '" + v + "'");
      o.offline_delay = v == "1";
    }
    else if (a == "--duration") {
      const std::string v = val();
      char* end = nullptr;
      o.duration = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(o.duration > 0))
        return fail(ExitCode::ConfigError, "bad argument", "--duration must be a positive number of seconds, not '" + v + "'");
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--version") {
      std::printf("softgrip-rig %s (wire protocol v%d)\n", SOFTGRIP_VERSION, static_cast<int>(io::kProtocolVersion));
      return 0;
    } else {
      std::fprintf(stderr, "softgrip-rig: unknown argument %s\n%s", a.c_str(), kUsage);
      return static_cast<int>(ExitCode::ConfigError);
    }
  }
  if (o.config.empty()) {
    std::fprintf(stderr, "softgrip-rig: --config is required\n%s", kUsage);
    return static_cast<int>(ExitCode::ConfigError);
  }
  return -1;
}

// What one run drives: exactly one of a bending-angle controller, a fingertip one, the
// two-finger gripper's or a hand's, with its reference.
struct Run {
  apps::RigConfig cfg;
  std::unique_ptr<ControllerT<2>> ctrl;
  std::unique_ptr<ReferenceGenerator2> ref;
  std::unique_ptr<TipControllerT<2>> tip_ctrl;
  std::shared_ptr<TipReferenceGenerator> tip_ref;
  std::unique_ptr<GripperControllerT> grip_ctrl;
  std::shared_ptr<const GraspReferenceGenerator> grip_ref;
  std::unique_ptr<FingerwiseControllerT<2>> hand_ctrl;  // K fingers
  std::shared_ptr<apps::StackedReference> hand_ref;
  rt::RealtimeMode rt_mode;

  std::string name() const {
    return hand_ctrl ? hand_ctrl->name() : grip_ctrl ? grip_ctrl->name() : tip_ctrl ? tip_ctrl->name() : ctrl->name();
  }
  const SignalSet& signals() const {
    return hand_ctrl ? hand_ctrl->signals() : grip_ctrl ? grip_ctrl->signals()
           : tip_ctrl ? tip_ctrl->signals() : ctrl->signals();
  }
};

void buildHand(const Options& o, Run& r, const apps::IdentifiedParams* params) {
  if (o.gripper) throw apps::ConfigError("--hand and --gripper: one at a time");
  if (!r.cfg.hand.present)
    throw apps::ConfigError("--hand: " + o.config + " has no [hand] table (fingers 2..K's [[hand.segment]] "
                            "calibration; docs/rig.md, \"A hand of K fingers\")");
  if (!o.controller_name.empty()) r.cfg.hand.controller = o.controller_name;
  r.hand_ctrl = apps::makeHandController(r.cfg, params);
  apps::applyReferenceArg(o.reference_arg, r.cfg.reference);
  r.hand_ref = apps::makeHandReference(r.cfg);
}

void buildGripper(const Options& o, Run& r, const apps::IdentifiedParams* params) {
  if (!r.cfg.gripper.present)
    throw apps::ConfigError("--gripper: " + o.config + " has no [gripper] table (finger 2's [[gripper.segment]] "
                            "calibration; examples/gripper.toml, docs/rig.md)");
  apps::requireThesisPlant(r.cfg, "--gripper");
  r.grip_ctrl = apps::makeGripperController(r.cfg, o.controller_name.empty() ? r.cfg.gripper.controller : o.controller_name,
                                            params);
  r.grip_ref = onGraspClock(*r.grip_ctrl, apps::makeGraspReference(o.reference_arg == "config" ? r.cfg.gripper.reference
                                                                                              : o.reference_arg));
}

void buildFinger(const Options& o, Run& r, const std::string& name, const apps::IdentifiedParams* params) {
  if (apps::isTipController(name)) {
    r.tip_ctrl = apps::makeTipController(r.cfg, name, params);
    r.tip_ref = apps::makeTipReference(o.reference_arg == "config" ? r.cfg.tip.reference : o.reference_arg);
    if (!o.offline && r.cfg.tip.source == "none")
      throw apps::ConfigError("--controller " + name + " reads the fingertip, but the rig has no tip source: "
                              "set [tip] source = \"udp\" in " + o.config);
    return;
  }
  apps::applyReferenceArg(o.reference_arg, r.cfg.reference);
  r.ctrl = apps::makeController(r.cfg, name, params);
  r.ref = apps::makeReference(r.cfg.reference);
}

// Reads the config and builds the controller and reference; throws ConfigError (or
// invalid_argument for the realtime mode).
void buildRun(const Options& o, Run& r) {
  r.cfg = apps::loadRigConfig(o.config);
  if (!o.device.empty()) r.cfg.device = o.device;
  std::unique_ptr<apps::IdentifiedParams> params;
  if (!o.params_path.empty()) params = std::make_unique<apps::IdentifiedParams>(apps::loadIdentifiedParams(o.params_path));
  if (o.hand) buildHand(o, r, params.get());
  else if (o.gripper) buildGripper(o, r, params.get());
  else buildFinger(o, r, o.controller_name.empty() ? r.cfg.controller.name : o.controller_name, params.get());
  r.rt_mode = rt::parseRealtimeMode(o.realtime.empty() ? r.cfg.realtime : o.realtime);
}

// --publish refused before anything is opened: -1 to go on, else the exit code.
int checkPublish(const Options& o) {
  if (o.publish.empty()) return -1;
  std::string host;
  int port = 0;
  try {
    io::parseHostPort(o.publish, host, port);
  } catch (const std::invalid_argument& e) {
    return fail(ExitCode::ConfigError, "bad argument", std::string("--publish ") + e.what());
  }
  if (port == 0) return fail(ExitCode::ConfigError, "bad argument", "--publish " + o.publish + ": the view's port must not be 0");
  if (o.offline)
    return fail(ExitCode::ConfigError, "bad argument", "--publish is for a run on the link; an --offline run is "
                "over at once: open its log (softgrip view --log, softgrip convert)");
  return -1;
}

// The models the run's controllers started from (and, offline, the plants they ran on), for
// the record's header: --params, and a hand's [[hand.finger]] files by finger.
void addModelSettings(const Options& o, const Run& r, bool offline, rt::RecordSettings& s) {
  if (!o.params_path.empty()) s.emplace_back("params", o.params_path);
  if (offline && !r.cfg.virtual_rig.finger.empty()) s.emplace_back("virtual_rig.finger", r.cfg.virtual_rig.finger);
  if (!r.hand_ctrl) return;
  for (std::size_t i = 0; i < r.cfg.hand.finger.size(); ++i) {
    const apps::HandFingerConfig& f = r.cfg.hand.finger[i];
    const std::string finger = "hand.finger" + std::to_string(i + 2);
    if (!f.params.empty()) s.emplace_back(finger + ".params", f.params);
    if (offline && !f.plant.empty()) s.emplace_back(finger + ".plant", f.plant);
  }
}

int runOfflineTwin(const Options& o, Run& r, const std::string& log_path) {
  try {
    rt::RecordSettings settings = {{"runner", "softgrip-rig --offline"}, {"config", o.config},
                                   {"controller", r.name()},
                                   {"reference", o.reference_arg}, {"rate_hz", std::to_string(r.cfg.loop.rate_hz)}};
    addModelSettings(o, r, true, settings);
    const int delay = o.offline_delay;
    if (r.hand_ctrl) return runOfflineHand(r.cfg, *r.hand_ctrl, *r.hand_ref, o.duration, log_path, delay, settings);
    if (r.grip_ctrl) return runOfflineGripper(r.cfg, *r.grip_ctrl, *r.grip_ref, o.duration, log_path, delay, settings);
    if (r.tip_ctrl) return runOffline<TipReference>(r.cfg, *r.tip_ctrl, *r.tip_ref, o.duration, log_path, delay, settings);
    return runOffline<JointReferenceT<2>>(r.cfg, *r.ctrl, *r.ref, o.duration, log_path, delay, settings);
  } catch (const std::exception& e) {  // the log could not be opened (path, signals)
    return fail(ExitCode::ConfigError, "log", e.what());
  }
}

// What a run on the link opens, in the order it is closed in reverse: the link, the tip
// stream, the view feed (it outlives the log thread), the log.
struct RunIo {
  std::unique_ptr<io::Transport> link;
  std::unique_ptr<io::TipReceiver> tips;
  std::unique_ptr<rt::RecordPublisher> feed;
  std::unique_ptr<rt::LogWriter> log;
};

// Real time first (mlockall also locks what is allocated below), then the link and the tip
// stream: -1 to go on, else the exit code.
int openLink(const Run& r, RunIo& io) {
  try {
    const rt::RealtimeResult rr = rt::setupRealtime(r.rt_mode, r.cfg.priority, r.cfg.cpu);
    if (!rr.warnings.empty()) std::fprintf(stderr, "softgrip-rig: warning: %s", rr.warnings.c_str());
  } catch (const rt::RealtimeError& e) {
    return fail(ExitCode::RealtimeError, "RealtimeError", e.what());
  }
  try {
    if (r.cfg.transport == "can") io.link = std::make_unique<io::SocketCanTransport>(r.cfg.can_interface);
    else io.link = std::make_unique<io::SerialTransport>(r.cfg.device, r.cfg.baud);
  } catch (const io::TransportError& e) {
    return fail(ExitCode::TransportError, "TransportError", e.what());
  }
  // The tip stream serves every finger of the run: one, the gripper's two, a hand's K (finger
  // ids tip.finger, tip.finger + 1, ...; gripper and hand tips in the hand frame).
  const int run_fingers = r.hand_ctrl ? r.cfg.hand.fingers : r.grip_ctrl ? 2 : 1;
  if (r.cfg.tip.source != "udp") return -1;
  try {
    io.tips = std::make_unique<io::TipReceiver>(r.cfg.tip.bind, r.cfg.tip.finger, run_fingers);
  } catch (const io::TransportError& e) {
    return fail(ExitCode::TransportError, "TransportError", e.what());
  } catch (const std::invalid_argument& e) {
    return fail(ExitCode::ConfigError, "config error", std::string("[tip] finger: ") + e.what());
  }
  return -1;
}

// The log with the run's settings in its header (docs/conventions.md section 5), and the view
// feed on it: -1 to go on, else the exit code.
int openLog(const Options& o, const Run& r, const std::string& log_path, RunIo& io) {
  try {
    rt::RecordSettings settings = {{"runner", "softgrip-rig"}, {"config", o.config}, {"controller", r.name()},
                                   {"reference", o.reference_arg}, {"rate_hz", std::to_string(r.cfg.loop.rate_hz)},
                                   {"link", io.link->describe()}};
    addModelSettings(o, r, false, settings);
    const auto& names = r.signals().names();
    record::Layout layout =
        r.hand_ctrl ? record::Layout{r.cfg.hand.fingers, 2, record::Space::Joint, record::kRigTiming, names}
                    : rt::rigLayout(r.grip_ctrl ? rt::LogSpace::Gripper : r.tip_ctrl ? rt::LogSpace::Tip : rt::LogSpace::Joint,
                                    names);
    if (io.tips && (r.hand_ctrl || r.grip_ctrl)) layout.groups |= record::kTipSample;  // every finger's camera tip
    io.log = std::make_unique<rt::LogWriter>(log_path, layout, settings);
  } catch (const std::exception& e) {
    return fail(ExitCode::ConfigError, "log", e.what());
  }
  if (o.publish.empty()) return -1;
  try {
    io.feed = std::make_unique<rt::RecordPublisher>(o.publish, io.log->header(), io.log->columnNames().size());
  } catch (const std::exception& e) {
    return fail(ExitCode::ConfigError, "bad argument", std::string("--publish ") + e.what());
  }
  io.log->attach(io.feed.get());
  return -1;
}

void announce(const Run& r, const RunIo& io) {
  std::fprintf(stdout, "softgrip-rig: %s on %s at %.0f Hz, watchdog %.1f ms\n", r.name().c_str(),
               io.link->describe().c_str(), r.cfg.loop.rate_hz, r.cfg.loop.watchdog_s * 1e3);
  if (io.tips)
    std::fprintf(stdout, "softgrip-rig: tip stream on udp %s (port %d), max age %.1f ms, on stale: %s\n",
                 r.cfg.tip.bind.c_str(), io.tips->port(), r.cfg.loop.tip_max_age_s * 1e3,
                 r.cfg.loop.tip_on_stale == rt::RigLoopConfig::TipStaleReaction::Hold ? "hold" : "vent");
  std::fflush(stdout);
}

void runLoop(rt::RigLoop& loop, Run& r, double duration) {
  if (r.hand_ctrl) {
    const auto& ref = r.hand_ref;
    const rt::HandReferenceFn reference = [&ref](double t, ReferenceT<Dynamic>& x) { ref->evaluate(t, x); };
    loop.run(*r.hand_ctrl, reference, rt::RunOptions{r.cfg.hand.fingers, duration, &g_stop});
  } else if (r.grip_ctrl) {
    const auto& ref = r.grip_ref;
    const rt::GripperReferenceFn reference = [&ref](double t, GripperReference& x) { ref->evaluate(t, x); };
    loop.run(*r.grip_ctrl, reference, duration, g_stop);
  } else if (r.tip_ctrl) {
    const auto& ref = r.tip_ref;
    const rt::TipReferenceFn reference = [&ref](double t, TipReference& x) { ref->evaluate(t, x); };
    loop.run(*r.tip_ctrl, reference, duration, g_stop);
  } else {
    const auto& ref = r.ref;
    const rt::ReferenceFn reference = [&ref](double t, ReferenceT<2>& x) { ref->evaluate(t, x); };
    loop.run(*r.ctrl, reference, duration, g_stop);
  }
}

// The run on the link; every error after the link was opened has vented (RigLoop) and maps to
// its exit code.
int runOnLink(rt::RigLoop& loop, Run& r, double duration) {
  try {
    runLoop(loop, r, duration);
    return 0;
  } catch (const std::invalid_argument& e) {  // before anything was sent: what the controller reads
    return fail(ExitCode::ConfigError, "config error", e.what());
  } catch (const rt::TipStale& e) {
    return fail(ExitCode::TipStale, "TipStale", std::string(e.what()) + "; vented");
  } catch (const io::VersionMismatch& e) {
    // before the first command: refused to start; during the run: a foreign frame, vented
    return fail(ExitCode::VersionMismatch, "VersionMismatch",
                std::string(e.what()) + (loop.summary().periods > 0 ? " (a frame during the run); vented" : "; refusing to start"));
  } catch (const io::ProtocolError& e) {
    return fail(ExitCode::ProtocolError, "ProtocolError", e.what());
  } catch (const io::TransportError& e) {
    return fail(ExitCode::TransportError, "TransportError", e.what());
  } catch (const io::WatchdogTimeout& e) {
    return fail(ExitCode::WatchdogTimeout, "WatchdogTimeout", std::string(e.what()) + "; vented");
  } catch (const io::SensorFault& e) {
    return fail(ExitCode::SensorFault, "SensorFault", std::string(e.what()) + "; vented");
  } catch (const rt::ReferenceFault& e) {
    return fail(ExitCode::ReferenceFault, "ReferenceFault", std::string(e.what()) + "; vented");
  } catch (const std::exception& e) {
    return fail(ExitCode::ProtocolError, "error", e.what());
  }
}

void printSummary(const rt::RigLoop& loop, const RunIo& io) {
  std::fputs(loop.summary().report().c_str(), stdout);
  if (io.feed)
    std::printf("view feed          %llu rows sent in %llu datagrams to %s, %llu dropped\n",
                static_cast<unsigned long long>(io.feed->rowsSent()),
                static_cast<unsigned long long>(io.feed->datagramsSent()), io.feed->address().c_str(),
                static_cast<unsigned long long>(io.feed->rowsDropped()));
  if (g_stop) std::fputs("stopped by signal\n", stdout);
}

void catchStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}
}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int code = parseOptions(argc, argv, o); code >= 0) return code;
  Run r;
  try {
    buildRun(o, r);
  } catch (const apps::ConfigError& e) {
    return fail(ExitCode::ConfigError, "config error", e.what());
  } catch (const std::invalid_argument& e) {
    return fail(ExitCode::ConfigError, "config error", std::string(o.realtime.empty() ? "loop.realtime: " : "--realtime: ") + e.what());
  }
  if (o.check) return printCheck(r.cfg);
  if (const int code = checkPublish(o); code >= 0) return code;
  const std::string log_path = o.log_given ? o.log_path : r.cfg.log_path;
  if (o.offline) return runOfflineTwin(o, r, log_path);
  RunIo io;
  if (const int code = openLink(r, io); code >= 0) return code;
  if (const int code = openLog(o, r, log_path, io); code >= 0) return code;
  catchStopSignals();
  rt::RigLoop loop(*io.link, r.cfg.loop, *io.log);
  loop.setTipSource(io.tips.get());
  announce(r, io);
  const int code = runOnLink(loop, r, o.duration);
  printSummary(loop, io);
  return code;
}
