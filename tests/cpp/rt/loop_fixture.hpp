// A board emulator on the master side of a real pty, the RigLoop on the slave side: the loop
// tests run the real transports, framing and timing, in one process.
#pragma once

#include <pty.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "softgrip/io/board_emulator.hpp"
#include "softgrip/io/serial_transport.hpp"
#include "softgrip/rt/realtime.hpp"
#include "softgrip/rt/rig_loop.hpp"

namespace softgrip::testing {

/// Chamber pressure follows the command through a 20 ms lag; q = 0.5 rad/bar * p. One finger
/// (2 segments) or a gripper (4).
class LagPlant : public io::BoardPlant {
 public:
  explicit LagPlant(int segments = 2) : n_(segments) {}
  int segments() const override { return n_; }
  void setCommand(const double c[2]) override {
    for (int i = 0; i < n_; ++i) cmd_[i] = c[i];
  }
  void advance(double dt) override {
    for (int i = 0; i < n_; ++i) p_[i] += dt / 0.02 * (cmd_[i] - p_[i]);
  }
  void read(double q[2], double p[2]) const override {
    for (int i = 0; i < n_; ++i) p[i] = p_[i], q[i] = 0.5 * p_[i];
  }
  void vent() override {
    for (int i = 0; i < n_; ++i) cmd_[i] = p_[i] = 0;
  }
  double pressure(int i) const { return p_[i]; }

 private:
  int n_;
  double cmd_[4] = {0, 0, 0, 0}, p_[4] = {0, 0, 0, 0};
};

/// Commands a constant pressure.
class ConstantController : public ControllerT<2> {
 public:
  explicit ConstantController(double p) { u_.setConstant(p); }
  void reset(const MeasurementT<2>&) override { ++resets; }
  const Vec<2>& step(double, const MeasurementT<2>& m, const ReferenceT<2>&) override {
    last_q = m.q;
    ++steps;
    return u_;
  }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "constant"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 2; }
  SignalSet signals_;
  Vec2 u_, last_q = Vec2::Zero();
  int resets = 0;
  long steps = 0;
};

/// Commands a constant pressure and exposes signals whose values a test can recompute
/// from the log's own columns: the angles it saw (= the row's q_i), how many steps it ran
/// (+1 in exactly the periods with a new sensor frame, i.e. a new seq) and the time it
/// was given. One name needs sanitising for the CSV header ("t seen [s]").
class SignalController : public ConstantController {
 public:
  explicit SignalController(double p) : ConstantController(p) {
    signals_ = SignalSet({"q_seen_1", "q_seen_2", "steps", "t seen [s]"});
  }
  const Vec<2>& step(double dt, const MeasurementT<2>& m, const ReferenceT<2>& r) override {
    const Vec<2>& u = ConstantController::step(dt, m, r);
    signals_[0] = m.q[0];
    signals_[1] = m.q[1];
    signals_[2] = double(steps);
    signals_[3] = m.t;
    return u;
  }
};

inline io::SegmentCalibration testSegment(int ch) {
  io::SegmentCalibration s;
  s.flex = {ch, 2048, 0.001, -1.0, 2.0};
  s.pressure = {ch, 400, 0.0005, -0.2, 1.6};
  s.valve = {ch, 0, 1365, 4095};
  s.p_max_bar = 1.5;
  return s;
}

struct PtyPair {
  int master = -1, slave = -1;
  PtyPair() {
    if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) throw std::runtime_error("openpty failed");
    io::makeRaw(slave, 0, "pty slave");
  }
};

/// Makes the calling (test) thread real-time where permitted.
inline void realtimeTestThread() {
  static const bool once = [] {
    rt::setupRealtime(rt::RealtimeMode::Try, 80, -1, 0, false);
    return true;
  }();
  (void)once;
}

/// Runs the board emulator in a thread for the lifetime of the object.
class BoardThread {
 public:
  /// `segments`: 2 (one finger on channels 0-1) or 4 (a gripper on channels 0-3); the
  /// emulator stops by itself after `max_s` seconds; it serves `channels` channels (HelloAck).
  BoardThread(int master_fd, const io::FaultInjection& fi = {}, int segments = 2, double max_s = 10.0,
              int channels = io::kDefaultChannels)
      : link_(io::SerialTransport::fromFd(master_fd, "pty master")), plant_(segments) {
    realtimeTestThread();
    for (int i = 0; i < segments; ++i) cfg_.segment[i] = testSegment(i);
    cfg_.channels = channels;
    cfg_.faults = fi;
    cfg_.command_timeout_s = 0.2;  // generous, as the watchdog: this VM stalls now and then
    emu_ = std::make_unique<io::BoardEmulator>(link_, plant_, cfg_);
    thread_ = std::thread([this, max_s] {
      // A busy 2-core CI machine delays ordinary threads by tens of ms: the board and the
      // loop run SCHED_FIFO where permitted, as on the rig (a warning-free no-op elsewhere).
      rt::setupRealtime(rt::RealtimeMode::Try, 70, -1, 0, false);
      emu_->run(stop_, max_s);
    });
  }
  ~BoardThread() { stop(); }
  /// Stops the emulator; events() and plant() are final (and race-free) afterwards.
  void stop() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
  }
  /// Waits until the board has received a Vent - an event, not a time bound: the loop's
  /// vent() waits only 100 ms of wall time for the board's confirmation, which a host stall
  /// can outlast - then stops the emulator. False if no Vent came (the 30 s only keep a
  /// broken loop from hanging the suite).
  bool ventedAndStopped() {
    for (int i = 0; i < 30000 && emu_->events().vent_received_ns == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stop();
    return emu_->events().vent_received_ns != 0;
  }
  const io::BoardEvents& events() const { return emu_->events(); }
  LagPlant& plant() { return plant_; }

 private:
  io::SerialTransport link_;
  LagPlant plant_;
  io::BoardConfig cfg_;
  std::unique_ptr<io::BoardEmulator> emu_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

inline rt::RigLoopConfig testLoopConfig() {
  realtimeTestThread();
  rt::RigLoopConfig c;
  c.segment[0] = testSegment(0);
  c.segment[1] = testSegment(1);
  c.handshake_timeout_s = 0.5;
  // This machine is a VM whose vCPUs the host sometimes deschedules for >20 ms; tests that
  // are not about the watchdog use a generous one so such hiccups do not fail them.
  c.watchdog_s = 0.2;
  return c;
}

inline void zeroReference(double, ReferenceT<2>& r) {
  r.q.setZero();
  r.dq.setZero();
  r.ddq.setZero();
}

}  // namespace softgrip::testing
