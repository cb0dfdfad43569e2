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
    "(--version 1: a board of protocol v1, which softgrip-rig refuses).\n";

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
}  // namespace

int main(int argc, char** argv) {
  std::string config, link;
  double duration = -1;
  std::string realtime = "try";
  io::FaultInjection fi;
  std::string tip_udp, truth_log;
  bool gripper = false, hand = false;
  int channels = io::kDefaultChannels;
  double dropout_at = -1, dropout_ms = 0;
  apps::TipSenderFaults tf;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "softgrip-virtual-rig: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--config") config = val();
    else if (a == "--link") link = val();
    else if (a == "--gripper") gripper = true;
    else if (a == "--hand") hand = true;
    else if (a == "--channels") channels = static_cast<int>(number("--channels", val()));
    else if (a == "--duration") duration = number("--duration", val());
    else if (a == "--realtime") realtime = val();
    else if (a == "--stop-after") fi.stop_after_s = number("--stop-after", val());
    else if (a == "--corrupt") fi.corrupt_fraction = number("--corrupt", val());
    else if (a == "--drop") fi.drop_fraction = number("--drop", val());
    else if (a == "--pause-at") fi.pause_at_s = number("--pause-at", val());
    else if (a == "--pause-ms") fi.pause_ms = number("--pause-ms", val());
    else if (a == "--nan-at") fi.nan_at_s = number("--nan-at", val());
    else if (a == "--nan-channel") fi.nan_channel = static_cast<int>(number("--nan-channel", val()));
    else if (a == "--out-of-range-at") fi.out_of_range_at_s = number("--out-of-range-at", val());
    else if (a == "--version" && (i + 1 >= argc || std::strncmp(argv[i + 1], "--", 2) == 0)) {
      std::printf("softgrip-virtual-rig %s (wire protocol v%d)\n", SOFTGRIP_VERSION, static_cast<int>(io::kProtocolVersion));
      return 0;
    }
    else if (a == "--version") fi.version = static_cast<int>(number("--version", val()));
    else if (a == "--seed") fi.seed = static_cast<std::uint32_t>(number("--seed", val()));
    else if (a == "--clock-step-at") fi.clock_step_at_s = number("--clock-step-at", val());
    else if (a == "--clock-step-ms") fi.clock_step_ms = number("--clock-step-ms", val());
    else if (a == "--replay-at") fi.replay_at_s = number("--replay-at", val());
    else if (a == "--replay-count") fi.replay_count = static_cast<int>(number("--replay-count", val()));
    else if (a == "--reorder-at") fi.reorder_at_s = number("--reorder-at", val());
    else if (a == "--duplicate-at") fi.duplicate_at_s = number("--duplicate-at", val());
    else if (a == "--duplicate-count") fi.duplicate_count = static_cast<int>(number("--duplicate-count", val()));
    else if (a == "--freeze-at") fi.freeze_at_s = number("--freeze-at", val());
    else if (a == "--foreign-at") fi.foreign_at_s = number("--foreign-at", val());
    else if (a == "--heartbeat-ms") fi.heartbeat_every_ms = number("--heartbeat-ms", val());
    else if (a == "--error-at") fi.error_at_s = number("--error-at", val());
    else if (a == "--reserved-status-at") fi.reserved_status_at_s = number("--reserved-status-at", val());
    else if (a == "--adc-overrun-at") fi.adc_overrun_at_s = number("--adc-overrun-at", val());
    else if (a == "--adc-overrun-frames") fi.adc_overrun_frames = static_cast<int>(number("--adc-overrun-frames", val()));
    else if (a == "--self-vent-at") fi.self_vent_at_s = number("--self-vent-at", val());
    else if (a == "--tip-udp") tip_udp = val();
    else if (a == "--truth-log") truth_log = val();
    else if (a == "--camera-dropout-at") dropout_at = number("--camera-dropout-at", val());
    else if (a == "--camera-dropout-ms") dropout_ms = number("--camera-dropout-ms", val());
    else if (a == "--tip-silent-at") tf.silent_at_s = number("--tip-silent-at", val());
    else if (a == "--tip-silent-ms") tf.silent_ms = number("--tip-silent-ms", val());
    else if (a == "--tip-future-at") tf.future_at_s = number("--tip-future-at", val());
    else if (a == "--tip-future-s") tf.future_s = number("--tip-future-s", val());
    else if (a == "--malformed-tip-at") tf.malformed_at_s = number("--malformed-tip-at", val());
    else if (a == "--malformed-tip-count") tf.malformed_count = static_cast<int>(number("--malformed-tip-count", val()));
    else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "softgrip-virtual-rig: unknown argument %s\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (config.empty()) {
    std::fprintf(stderr, "softgrip-virtual-rig: --config is required\n%s", kUsage);
    return 2;
  }
  if (fi.corrupt_fraction < 0 || fi.corrupt_fraction > 1 || fi.drop_fraction < 0 || fi.drop_fraction > 1 ||
      fi.version < 0 || fi.version > 255 || fi.replay_count < 1 || fi.replay_count > 50 || fi.duplicate_count < 1 ||
      fi.adc_overrun_frames < 1 || fi.heartbeat_every_ms < 0 || fi.nan_channel < -1 || fi.nan_channel >= channels ||
      channels < 1 || channels > io::kMaxChannels) {
    std::fprintf(stderr, "softgrip-virtual-rig: --corrupt/--drop must be in [0, 1], --version in [0, 255], "
                 "--replay-count in [1, 50], --duplicate-count and --adc-overrun-frames >= 1, --heartbeat-ms >= 0, "
                 "--channels in [1, 16], --nan-channel in [0, channels - 1]\n");
    return 2;
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  try {
    const apps::RigConfig cfg = apps::loadRigConfig(config);
    if (gripper && !cfg.gripper.present)
      throw apps::ConfigError("--gripper: " + config + " has no [gripper] table (finger 2's [[gripper.segment]] "
                              "calibration; examples/gripper.toml, docs/rig.md)");
    if (hand && (gripper || !tip_udp.empty()))
      throw apps::ConfigError("--hand: the hand serves neither the gripper nor a tip stream");
    if (hand && !cfg.hand.present)
      throw apps::ConfigError("--hand: " + config + " has no [hand] table (fingers 2..K's [[hand.segment]] "
                              "calibration; docs/rig.md, \"A hand of K fingers\")");
    if (!truth_log.empty() && (gripper || hand))
      throw apps::ConfigError("--truth-log: one finger only (the gripper prints 'gripper_final ...' at exit)");
    if (hand && channels < 2 * cfg.hand.fingers)
      throw apps::ConfigError("--hand: " + std::to_string(cfg.hand.fingers) + " fingers need " +
                              std::to_string(2 * cfg.hand.fingers) + " channels; give --channels " +
                              std::to_string(2 * cfg.hand.fingers));
    VirtualRigConfig vc = apps::virtualRigConfig(cfg);
    if (!tip_udp.empty()) vc.camera.enabled = true;
    if (dropout_at >= 0) vc.camera.dropout_start = dropout_at, vc.camera.dropout_end = dropout_at + dropout_ms * 1e-3;
    std::unique_ptr<apps::VirtualRigPlant> finger;
    std::unique_ptr<apps::GripperRigPlant> grip;
    std::unique_ptr<apps::HandRigPlant> fingers;
    if (gripper) {
      GripperRigConfig gc = apps::gripperRigConfig(cfg);
      for (VirtualRigConfig& f : gc.finger) {  // the cameras of both fingers, for --tip-udp
        if (!tip_udp.empty()) f.camera.enabled = true;
        f.camera.dropout_start = vc.camera.dropout_start, f.camera.dropout_end = vc.camera.dropout_end;
      }
      grip = std::make_unique<apps::GripperRigPlant>(cfg, gc);
    }
    else if (hand) fingers = std::make_unique<apps::HandRigPlant>(cfg);
    else finger = std::make_unique<apps::VirtualRigPlant>(cfg, vc);
    io::BoardPlant& plant = gripper ? static_cast<io::BoardPlant&>(*grip)
                            : hand  ? static_cast<io::BoardPlant&>(*fingers)
                                    : *finger;
    // One sender per finger: finger id tip.finger (+ 1 for the gripper's second), each frame's
    // tip in the camera's plane frame (the finger's base frame; the gripper frame).
    std::vector<std::unique_ptr<apps::TipSender>> tips;
    if (!tip_udp.empty()) {
      try {
        for (int f = 0; f < (gripper ? 2 : 1); ++f)
          tips.push_back(std::make_unique<apps::TipSender>(tip_udp, cfg.tip.finger + f, tf));
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "softgrip-virtual-rig: --tip-udp %s\n", e.what());
        return 2;
      }
      if (gripper)
        grip->onAdvance([&tips](const GripperRig& g) {
          for (std::size_t f = 0; f < tips.size(); ++f) tips[f]->onSample(g.time(), g.measurement().tips[f]);
        });
    }
    // The board's sample period in whole us, as it stamps its frames (io/board_emulator.cpp).
    const std::int64_t period_us = static_cast<std::int64_t>(std::llround(1e9 / cfg.loop.rate_hz)) / 1000;
    // Room for the run (or two minutes) at the board's rate: no growth while it streams.
    const double keep_s = truth_log.empty() ? 0.0 : (duration > 0 ? duration + 1 : 120);
    apps::TipTruthLog truth(period_us, static_cast<std::size_t>(cfg.loop.rate_hz * keep_s));
    if (finger && (!tips.empty() || !truth_log.empty()))
      finger->onAdvance([&tips, &truth, record = !truth_log.empty()](const VirtualRig2& rig) {
        if (!tips.empty()) tips[0]->onSample(rig);
        if (record) truth.onSample(rig);
      });
    io::BoardConfig bc;
    bc.rate_hz = cfg.loop.rate_hz;
    bc.command_timeout_s = cfg.virtual_rig.command_timeout_s;
    bc.channels = channels;
    for (int i = 0; i < plant.segments(); ++i) bc.segment[i] = cfg.loop.segment[i];
    bc.faults = fi;

    int master = -1, slave = -1;
    char name[256] = {};
    if (openpty(&master, &slave, name, nullptr, nullptr) != 0) {
      std::fprintf(stderr, "softgrip-virtual-rig: openpty failed: %s\n", std::strerror(errno));
      return 3;
    }
    // Raw mode on the slave now, before anyone opens it: a cooked pty would echo our frames
    // back to us. We keep the slave open so that a host closing it is not a hang-up for us.
    io::makeRaw(slave, 0, name);
    if (!link.empty()) {
      ::unlink(link.c_str());
      if (::symlink(name, link.c_str()) != 0) {
        std::fprintf(stderr, "softgrip-virtual-rig: cannot create symlink %s: %s\n", link.c_str(), std::strerror(errno));
        return 3;
      }
    }
    signal(SIGINT, onSignal);
    signal(SIGTERM, onSignal);
    const rt::RealtimeResult r = rt::setupRealtime(rt::parseRealtimeMode(realtime), 70, -1);
    if (!r.warnings.empty()) std::fprintf(stderr, "softgrip-virtual-rig: warning: %s", r.warnings.c_str());
    std::printf("pty %s\n", name);
    if (!link.empty()) std::printf("link %s\n", link.c_str());
    auto board_link = io::SerialTransport::fromFd(master, name);
    io::BoardEmulator emu(board_link, plant, bc);
    emu.run(g_stop, duration, stdout);
    if (grip) grip->report(stdout);
    if (!tips.empty()) {
      std::uint64_t sent = 0, malformed = 0;
      for (const auto& t : tips) sent += t->sent(), malformed += t->malformedSent();
      std::printf("tip_stats sent=%llu malformed=%llu\n", static_cast<unsigned long long>(sent),
                  static_cast<unsigned long long>(malformed));
    }
    if (!truth_log.empty()) {
      truth.write(truth_log);
      std::printf("truth_log rows=%zu path=%s\n", truth.size(), truth_log.c_str());
    }
    if (!link.empty()) ::unlink(link.c_str());
    ::close(slave);
  } catch (const apps::ConfigError& e) {
    std::fprintf(stderr, "softgrip-virtual-rig: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "softgrip-virtual-rig: %s\n", e.what());
    return 3;
  }
  return 0;
}
