// What the real-time loop tests on a pty share beyond loop_fixture.hpp (the board thread, the
// pty, the finger controllers): runs that last a number of control steps rather than a wall
// duration, a fingertip run's tip stream on loopback UDP, and the gripper's controller,
// config and reference. Used by test_rig_loop.cpp and test_rt_discipline.cpp.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <utility>

#include "loop_fixture.hpp"
#include "softgrip/io/monotonic_clock.hpp"
#include "softgrip/io/tip_datagram.hpp"
#include "softgrip/io/tip_receiver.hpp"

namespace softgrip::testing {

/// `reference`, which also sets `stop` at its n-th call. The reference is called once per
/// stepped period (a new sensor frame), and the loop checks `stop` before its next sleep, so a
/// run with duration -1 steps exactly n times whatever the host's speed: its length is a count
/// of periods, not a wall time that host steal can fill with skipped deadlines.
template <class Fn, class Reference>
Fn stopAfterStepsT(Fn reference, long n, std::atomic<bool>& stop) {
  auto calls = std::make_shared<long>(0);
  return [reference, n, &stop, calls](double t, Reference& r) {
    reference(t, r);
    if (++*calls >= n) stop.store(true);
  };
}
inline rt::ReferenceFn stopAfterSteps(rt::ReferenceFn reference, long n, std::atomic<bool>& stop) {
  return stopAfterStepsT<rt::ReferenceFn, ReferenceT<2>>(std::move(reference), n, stop);
}
inline rt::TipReferenceFn stopAfterSteps(rt::TipReferenceFn reference, long n, std::atomic<bool>& stop) {
  return stopAfterStepsT<rt::TipReferenceFn, TipReference>(std::move(reference), n, stop);
}
inline rt::GripperReferenceFn stopAfterSteps(rt::GripperReferenceFn reference, long n, std::atomic<bool>& stop) {
  return stopAfterStepsT<rt::GripperReferenceFn, GripperReference>(std::move(reference), n, stop);
}

/// A tracker on loopback UDP for the lifetime of the object: a valid tip at 60 Hz to `port`
/// from its own thread, stamped with CLOCK_MONOTONIC (one stack buffer: no allocation).
class TipTracker {
 public:
  /// Returns once the first datagram is sent: it waits in the receiver's socket before any
  /// run starts.
  explicit TipTracker(int port) {
    thread_ = std::thread([this, port] {
      const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in to{};
      to.sin_family = AF_INET;
      to.sin_port = htons(static_cast<std::uint16_t>(port));
      inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
      io::TipSample s;
      s.status = io::TipStatus::Valid, s.x = 0.09f, s.y = 0.08f, s.quality_um = 10;
      std::uint8_t buf[io::kTipDatagramSize];
      for (std::uint32_t seq = 0; sending_.load(); ++seq) {
        s.seq = seq;
        s.capture_time_us = static_cast<std::uint64_t>(io::monotonicNs() / 1000);
        ::sendto(fd, buf, io::encodeTipDatagram(s, buf), 0, reinterpret_cast<sockaddr*>(&to), sizeof(to));
        first_sent_.store(true);
        std::this_thread::sleep_for(std::chrono::microseconds(16667));
      }
      ::close(fd);
    });
    while (!first_sent_.load()) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  ~TipTracker() {
    sending_ = false;
    thread_.join();
  }

 private:
  std::atomic<bool> sending_{true}, first_sent_{false};
  std::thread thread_;
};

/// A slow circle around (0.09, 0.08) m for the fingertip controllers.
inline void tipReference(double t, TipReference& r) {
  r.x = Vec2(0.09 + 0.005 * std::sin(t), 0.08);
  r.dx = Vec2(0.005 * std::cos(t), 0.0);
  r.ddx = Vec2(-0.005 * std::sin(t), 0.0);
}

/// A gripper controller of the tests only: commands a fixed pressure per segment.
class FixedGripperController : public GripperControllerT {
 public:
  explicit FixedGripperController(const Vec<4>& u) : u_(u) {}
  void reset(const MeasurementT<4>&) override {}
  const Vec<4>& step(double, const MeasurementT<4>& m, const GripperReference&) override {
    last_q = m.q;
    ++steps;
    return u_;
  }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "fixed-gripper"; }
  const SignalSet& signals() const override { return signals_; }
  int n() const override { return 4; }
  Vec<4> u_, last_q = Vec<4>::Zero();
  long steps = 0;

 private:
  SignalSet signals_;
};

/// testLoopConfig() with all four segments (a gripper on channels 0-3).
inline rt::RigLoopConfig gripperLoopConfig() {
  rt::RigLoopConfig c = testLoopConfig();
  for (int i = 0; i < 4; ++i) c.segment[i] = testSegment(i);
  return c;
}

inline void gripperReference(double t, GripperReference& r) {
  r.xL = Vec2(0.01 + 0.01 * std::sin(3 * t), 0.081 - 0.017 * std::sin(3 * t));
  r.dxL = Vec2(0.03 * std::cos(3 * t), -0.051 * std::cos(3 * t));
  r.ddxL = Vec2(-0.09 * std::sin(3 * t), 0.153 * std::sin(3 * t));
  r.xE = Vec2(0.02, 0.0);
  r.dxE.setZero();
  r.ddxE.setZero();
}

}  // namespace softgrip::testing
