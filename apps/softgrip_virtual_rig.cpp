// softgrip-virtual-rig: plays the rig's microcontroller board on a pseudo-terminal, with the
// virtual rig's simulated finger (plant layer) behind it, so that softgrip-rig can be run and
// tested for real without hardware. Prints "pty <path>" first; then one line per event.
// With --tip-udp it is also the tracker: its camera model's frames go to the rig as tip
// datagrams (docs/protocol.md "Tip stream").
#include <pty.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "gripper_setup.hpp"
#include "hand_setup.hpp"
#include "rig_config.hpp"
#include "rig_setup.hpp"
#include "tip_sender.hpp"
#include "softgrip/io/errors.hpp"
#include "softgrip/io/messages.hpp"
#include "softgrip/rt/realtime.hpp"

using namespace softgrip;

namespace {
std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

const char* kUsage =
    "usage: softgrip-virtual-rig --config rig.toml [--gripper | --hand] [--channels N] [--link PATH] [--duration S]\n"
    "         [--realtime MODE]\n"
    "         [--stop-after S] [--corrupt FRACTION] [--drop FRACTION] [--pause-at S --pause-ms MS]\n"
    "         [--nan-at S [--nan-channel C]] [--out-of-range-at S] [--version V] [--seed N]\n"
    "         [--clock-step-at S --clock-step-ms MS] [--replay-at S [--replay-count N]]\n"
    "         [--reorder-at S] [--duplicate-at S [--duplicate-count N]] [--freeze-at S]\n"
    "         [--foreign-at S] [--heartbeat-ms MS] [--error-at S] [--reserved-status-at S]\n"
    "         [--adc-overrun-at S [--adc-overrun-frames N]] [--self-vent-at S]\n"
    "         [--tip-udp HOST:PORT [--camera-dropout-at S --camera-dropout-ms MS]\n"
    "          [--tip-silent-at S --tip-silent-ms MS] [--malformed-tip-at S [--malformed-tip-count N]]\n"
    "          [--tip-future-at S [--tip-future-s S]]] [--truth-log PATH]\n"
    "Emulates the rig's board on a pty (its path is printed as 'pty <path>'); --link makes a\n"
    "symlink to it. Fault injection times are seconds after the handshake. See docs/rig.md.\n"
    "--tip-udp sends the camera's frames ([virtual_rig.camera], turned on) to the rig's tip\n"
    "receiver; a camera dropout sends its frames as Lost, a silent window sends nothing.\n"
    "--gripper serves the two-finger gripper of [gripper] (finger 1 on [[segment]]'s channels,\n"
    "finger 2 on [[gripper.segment]]'s) holding the object; at exit it prints 'gripper_final ...'\n"
    "(the object's pose, whether it dropped, the chamber pressures); with --tip-udp both fingers'\n"
    "cameras send their tips (finger ids tip.finger, tip.finger + 1), in the gripper frame.\n"
    "--hand serves the hand of [hand]: K fingers of two segments on [[segment]]'s and [[hand.segment]]'s\n"
    "     channels (the board needs --channels 2K or more).\n"
    "--truth-log PATH (one finger): at exit writes the plant's true tip at every board sample\n"
    "     (board_time_us, t, x_tip, y_tip) and prints 'truth_log rows=N path=PATH'.\n"
    "--channels N: the board serves N flex, pressure and valve channels (1..16, default 4; HelloAck).\n"
    "--version without a value (last, or before another --option) prints\n"
    "'softgrip-virtual-rig VERSION (wire protocol vN)' and exits; --version V claims protocol version V\n"
    "(--version 1 or 2: a board of protocol v1 or v2, which softgrip-rig refuses).\n";

#ifndef SOFTGRIP_VERSION
#error "SOFTGRIP_VERSION (the CMake project version) must be defined by the build (apps/CMakeLists.txt)"
#endif

double number(const char* flag, const char* v) {
  char* end = nullptr;
  const double d = std::strtod(v, &end);
  if (end == v || *end != '\0') {
    std::fprintf(stderr, "softgrip-virtual-rig: %s: '%s' is not a number\n", flag, v);
    std::exit(2);
  }
  return d;
}

struct Options {
  std::string config, link, realtime = "try", tip_udp, truth_log;
  double duration = -1;
  io::FaultInjection fi;
  bool gripper = false, hand = false;
  int channels = io::kDefaultChannels;
  double dropout_at = -1, dropout_ms = 0;
  apps::TipSenderFaults tf;
};

// The command line's words, read one flag (and its value) at a time.
struct Args {
  int argc;
  char** argv;
  int i = 1;
  const char* value(const std::string& flag) {
    if (i + 1 >= argc) {
      std::fprintf(stderr, "softgrip-virtual-rig: %s needs a value\n%s", flag.c_str(), kUsage);
      std::exit(2);
    }
    return argv[++i];
  }
  double number(const std::string& flag) { return ::number(flag.c_str(), value(flag)); }
  int count(const std::string& flag) { return static_cast<int>(number(flag)); }
};

// The board's fault injections (io::FaultInjection); false when `a` is not one of them.
bool parseBoardFault(const std::string& a, Args& in, io::FaultInjection& fi) {
  if (a == "--stop-after") fi.stop_after_s = in.number(a);
  else if (a == "--corrupt") fi.corrupt_fraction = in.number(a);
  else if (a == "--drop") fi.drop_fraction = in.number(a);
  else if (a == "--pause-at") fi.pause_at_s = in.number(a);
  else if (a == "--pause-ms") fi.pause_ms = in.number(a);
  else if (a == "--nan-at") fi.nan_at_s = in.number(a);
  else if (a == "--nan-channel") fi.nan_channel = in.count(a);
  else if (a == "--out-of-range-at") fi.out_of_range_at_s = in.number(a);
  else if (a == "--version") fi.version = in.count(a);
  else if (a == "--seed") fi.seed = static_cast<std::uint32_t>(in.number(a));
  else if (a == "--clock-step-at") fi.clock_step_at_s = in.number(a);
  else if (a == "--clock-step-ms") fi.clock_step_ms = in.number(a);
  else if (a == "--replay-at") fi.replay_at_s = in.number(a);
  else if (a == "--replay-count") fi.replay_count = in.count(a);
  else if (a == "--reorder-at") fi.reorder_at_s = in.number(a);
  else if (a == "--duplicate-at") fi.duplicate_at_s = in.number(a);
  else if (a == "--duplicate-count") fi.duplicate_count = in.count(a);
  else if (a == "--freeze-at") fi.freeze_at_s = in.number(a);
  else if (a == "--foreign-at") fi.foreign_at_s = in.number(a);
  else if (a == "--heartbeat-ms") fi.heartbeat_every_ms = in.number(a);
  else if (a == "--error-at") fi.error_at_s = in.number(a);
  else if (a == "--reserved-status-at") fi.reserved_status_at_s = in.number(a);
  else if (a == "--adc-overrun-at") fi.adc_overrun_at_s = in.number(a);
  else if (a == "--adc-overrun-frames") fi.adc_overrun_frames = in.count(a);
  else if (a == "--self-vent-at") fi.self_vent_at_s = in.number(a);
  else return false;
  return true;
}

// The tip stream's options and its faults; false when `a` is not one of them.
bool parseTipOption(const std::string& a, Args& in, Options& o) {
  if (a == "--tip-udp") o.tip_udp = in.value(a);
  else if (a == "--truth-log") o.truth_log = in.value(a);
  else if (a == "--camera-dropout-at") o.dropout_at = in.number(a);
  else if (a == "--camera-dropout-ms") o.dropout_ms = in.number(a);
  else if (a == "--tip-silent-at") o.tf.silent_at_s = in.number(a);
  else if (a == "--tip-silent-ms") o.tf.silent_ms = in.number(a);
  else if (a == "--tip-future-at") o.tf.future_at_s = in.number(a);
  else if (a == "--tip-future-s") o.tf.future_s = in.number(a);
  else if (a == "--malformed-tip-at") o.tf.malformed_at_s = in.number(a);
  else if (a == "--malformed-tip-count") o.tf.malformed_count = in.count(a);
  else return false;
  return true;
}

bool faultsInRange(const io::FaultInjection& fi, int channels) {
  return !(fi.corrupt_fraction < 0 || fi.corrupt_fraction > 1 || fi.drop_fraction < 0 || fi.drop_fraction > 1 ||
           fi.version < 0 || fi.version > 255 || fi.replay_count < 1 || fi.replay_count > 50 || fi.duplicate_count < 1 ||
           fi.adc_overrun_frames < 1 || fi.heartbeat_every_ms < 0 || fi.nan_channel < -1 || fi.nan_channel >= channels ||
           channels < 1 || channels > io::kMaxChannels);
}

// -1 to go on, else the exit code (--help, --version without a value, a bad argument).
int parseOptions(int argc, char** argv, Options& o) {
  for (Args in{argc, argv}; in.i < argc; ++in.i) {
    const std::string a = argv[in.i];
    if (a == "--config") o.config = in.value(a);
    else if (a == "--link") o.link = in.value(a);
    else if (a == "--gripper") o.gripper = true;
    else if (a == "--hand") o.hand = true;
    else if (a == "--channels") o.channels = in.count(a);
    else if (a == "--duration") o.duration = in.number(a);
    else if (a == "--realtime") o.realtime = in.value(a);
    else if (a == "--version" && (in.i + 1 >= argc || std::strncmp(argv[in.i + 1], "--", 2) == 0)) {
      std::printf("softgrip-virtual-rig %s (wire protocol v%d)\n", SOFTGRIP_VERSION, static_cast<int>(io::kProtocolVersion));
      return 0;
    } else if (parseBoardFault(a, in, o.fi) || parseTipOption(a, in, o)) {
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "softgrip-virtual-rig: unknown argument %s\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (o.config.empty()) {
    std::fprintf(stderr, "softgrip-virtual-rig: --config is required\n%s", kUsage);
    return 2;
  }
  if (!faultsInRange(o.fi, o.channels)) {
    std::fprintf(stderr, "softgrip-virtual-rig: --corrupt/--drop must be in [0, 1], --version in [0, 255], "
                 "--replay-count in [1, 50], --duplicate-count and --adc-overrun-frames >= 1, --heartbeat-ms >= 0, "
                 "--channels in [1, 16], --nan-channel in [0, channels - 1]\n");
    return 2;
  }
  return -1;
}

// What the options ask of the config; throws ConfigError.
void checkAgainstConfig(const Options& o, const apps::RigConfig& cfg) {
  if (o.gripper && !cfg.gripper.present)
    throw apps::ConfigError("--gripper: " + o.config + " has no [gripper] table (finger 2's [[gripper.segment]] "
                            "calibration; examples/gripper.toml, docs/rig.md)");
  if (o.hand && (o.gripper || !o.tip_udp.empty()))
    throw apps::ConfigError("--hand: the hand serves neither the gripper nor a tip stream");
  if (o.hand && !cfg.hand.present)
    throw apps::ConfigError("--hand: " + o.config + " has no [hand] table (fingers 2..K's [[hand.segment]] "
                            "calibration; docs/rig.md, \"A hand of K fingers\")");
  if (o.gripper) apps::requireThesisPlant(cfg, "--gripper");
  if (!o.truth_log.empty() && (o.gripper || o.hand))
    throw apps::ConfigError("--truth-log: one finger only (the gripper prints 'gripper_final ...' at exit)");
  if (o.hand && o.channels < 2 * cfg.hand.fingers)
    throw apps::ConfigError("--hand: " + std::to_string(cfg.hand.fingers) + " fingers need " +
                            std::to_string(2 * cfg.hand.fingers) + " channels; give --channels " +
                            std::to_string(2 * cfg.hand.fingers));
}

// The plant behind the board: one finger, the gripper or a hand.
struct Plants {
  std::unique_ptr<apps::VirtualRigPlant> finger;
  std::unique_ptr<apps::GripperRigPlant> grip;
  std::unique_ptr<apps::HandRigPlant> fingers;
  io::BoardPlant& plant() const {
    return grip ? static_cast<io::BoardPlant&>(*grip) : fingers ? static_cast<io::BoardPlant&>(*fingers) : *finger;
  }
};

Plants makePlants(const Options& o, const apps::RigConfig& cfg) {
  VirtualRigConfig vc = apps::virtualRigConfig(cfg);
  if (!o.tip_udp.empty()) vc.camera.enabled = true;
  if (o.dropout_at >= 0) vc.camera.dropout_start = o.dropout_at, vc.camera.dropout_end = o.dropout_at + o.dropout_ms * 1e-3;
  Plants p;
  if (o.gripper) {
    GripperRigConfig gc = apps::gripperRigConfig(cfg);
    for (VirtualRigConfig& f : gc.finger) {  // the cameras of both fingers, for --tip-udp
      if (!o.tip_udp.empty()) f.camera.enabled = true;
      f.camera.dropout_start = vc.camera.dropout_start, f.camera.dropout_end = vc.camera.dropout_end;
    }
    p.grip = std::make_unique<apps::GripperRigPlant>(cfg, gc);
  } else if (o.hand) {
    p.fingers = std::make_unique<apps::HandRigPlant>(cfg);
  } else {
    p.finger = std::make_unique<apps::VirtualRigPlant>(cfg, vc);
  }
  return p;
}

using TipSenders = std::vector<std::unique_ptr<apps::TipSender>>;

// One sender per finger: finger id tip.finger (+ 1 for the gripper's second), each frame's
// tip in the camera's plane frame (the finger's base frame; the gripper frame). Throws
// invalid_argument for a bad --tip-udp.
void attachTipSenders(const Options& o, const apps::RigConfig& cfg, Plants& p, TipSenders& tips) {
  if (o.tip_udp.empty()) return;
  for (int f = 0; f < (o.gripper ? 2 : 1); ++f)
    tips.push_back(std::make_unique<apps::TipSender>(o.tip_udp, cfg.tip.finger + f, o.tf));
  if (p.grip)
    p.grip->onAdvance([&tips](const GripperRig& g) {
      for (std::size_t f = 0; f < tips.size(); ++f) tips[f]->onSample(g.time(), g.measurement().tips[f]);
    });
}

io::BoardConfig boardConfig(const Options& o, const apps::RigConfig& cfg, const io::BoardPlant& plant) {
  io::BoardConfig bc;
  bc.rate_hz = cfg.loop.rate_hz;
  bc.command_timeout_s = cfg.virtual_rig.command_timeout_s;
  bc.channels = o.channels;
  for (int i = 0; i < plant.segments(); ++i) bc.segment[i] = cfg.loop.segment[i];
  bc.faults = o.fi;
  return bc;
}

// The pty the board speaks on, in raw mode, and the --link symlink to it: false (and the
// reason on stderr) when either fails.
bool openPty(const Options& o, int& master, int& slave, char (&name)[256]) {
  if (openpty(&master, &slave, name, nullptr, nullptr) != 0) {
    std::fprintf(stderr, "softgrip-virtual-rig: openpty failed: %s\n", std::strerror(errno));
    return false;
  }
  // Raw mode on the slave now, before anyone opens it: a cooked pty would echo our frames
  // back to us. We keep the slave open so that a host closing it is not a hang-up for us.
  io::makeRaw(slave, 0, name);
  if (o.link.empty()) return true;
  ::unlink(o.link.c_str());
  if (::symlink(name, o.link.c_str()) == 0) return true;
  std::fprintf(stderr, "softgrip-virtual-rig: cannot create symlink %s: %s\n", o.link.c_str(), std::strerror(errno));
  return false;
}

void reportAtExit(const Options& o, const Plants& p, const TipSenders& tips, const apps::TipTruthLog& truth) {
  if (p.grip) p.grip->report(stdout);
  if (!tips.empty()) {
    std::uint64_t sent = 0, malformed = 0;
    for (const auto& t : tips) sent += t->sent(), malformed += t->malformedSent();
    std::printf("tip_stats sent=%llu malformed=%llu\n", static_cast<unsigned long long>(sent),
                static_cast<unsigned long long>(malformed));
  }
  if (!o.truth_log.empty()) {
    truth.write(o.truth_log);
    std::printf("truth_log rows=%zu path=%s\n", truth.size(), o.truth_log.c_str());
  }
}

// Builds the plant and the tip stream, opens the pty and serves the board until the run ends.
int serve(const Options& o) {
  const apps::RigConfig cfg = apps::loadRigConfig(o.config);
  checkAgainstConfig(o, cfg);
  Plants plants = makePlants(o, cfg);
  TipSenders tips;
  try {
    attachTipSenders(o, cfg, plants, tips);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "softgrip-virtual-rig: --tip-udp %s\n", e.what());
    return 2;
  }
  // The board's sample period in whole us, as it stamps its frames (io/board_emulator.cpp).
  const std::int64_t period_us = static_cast<std::int64_t>(std::llround(1e9 / cfg.loop.rate_hz)) / 1000;
  // Room for the run (or two minutes) at the board's rate: no growth while it streams.
  const double keep_s = o.truth_log.empty() ? 0.0 : (o.duration > 0 ? o.duration + 1 : 120);
  apps::TipTruthLog truth(period_us, static_cast<std::size_t>(cfg.loop.rate_hz * keep_s));
  if (plants.finger && (!tips.empty() || !o.truth_log.empty()))
    plants.finger->onAdvance([&tips, &truth, record = !o.truth_log.empty()](const VirtualRig2& rig) {
      if (!tips.empty()) tips[0]->onSample(rig);
      if (record) truth.onSample(rig);
    });
  const io::BoardConfig bc = boardConfig(o, cfg, plants.plant());
  int master = -1, slave = -1;
  char name[256] = {};
  if (!openPty(o, master, slave, name)) return 3;
  signal(SIGINT, onSignal);
  signal(SIGTERM, onSignal);
  const rt::RealtimeResult r = rt::setupRealtime(rt::parseRealtimeMode(o.realtime), 70, -1);
  if (!r.warnings.empty()) std::fprintf(stderr, "softgrip-virtual-rig: warning: %s", r.warnings.c_str());
  std::printf("pty %s\n", name);
  if (!o.link.empty()) std::printf("link %s\n", o.link.c_str());
  auto board_link = io::SerialTransport::fromFd(master, name);
  io::BoardEmulator emu(board_link, plants.plant(), bc);
  emu.run(g_stop, o.duration, stdout);
  reportAtExit(o, plants, tips, truth);
  if (!o.link.empty()) ::unlink(o.link.c_str());
  ::close(slave);
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int code = parseOptions(argc, argv, o); code >= 0) return code;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    return serve(o);
  } catch (const apps::ConfigError& e) {
    std::fprintf(stderr, "softgrip-virtual-rig: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softgrip-virtual-rig: %s\n", e.what());
    return 3;
  }
}
