// Rig IO benchmark: the per-period costs of the protocol and of the real-time plumbing
// (encode a SensorFrame, decode it byte by byte, CRC-32, COBS, SPSC ring push+pop, one
// round trip through a real pty). The budget is one 1 ms period; these are microseconds.
// Run: build/bench/bench_io
#include <pty.h>
#include <unistd.h>


#include <chrono>
#include <cstdio>

#include "softgrip/io/cobs.hpp"
#include "softgrip/io/crc32.hpp"
#include "softgrip/io/can_mapping.hpp"
#include "softgrip/io/frame_codec.hpp"
#include "softgrip/rt/replay_transport.hpp"
#include "softgrip/io/serial_transport.hpp"
#include "softgrip/rt/frame_admission.hpp"
#include "softgrip/rt/log_writer.hpp"
#include "softgrip/rt/rig_loop.hpp"
#include "softgrip/rt/spsc_ring.hpp"
#include "timing.hpp"

using namespace softgrip;
using bench::doNotOptimize;
using bench::report;
using bench::timePerCall;

namespace {
class Hold final : public ControllerT<2> {
 public:
  void reset(const MeasurementT<2>&) override {}
  const Vec<2>& step(double, const MeasurementT<2>&, const ReferenceT<2>&) override { return u_; }
  ControllerFault fault() const override { return ControllerFault::Ok; }
  std::string name() const override { return "hold"; }
  const SignalSet& signals() const override { return s_; }
  int n() const override { return 2; }

 private:
  Vec<2> u_ = Vec<2>::Constant(0.5);
  SignalSet s_;
};

// The loop's own cost per period (admission, calibration, checks, supervisor, command, log
// row), without the sleep: a 10 s scripted stream on a stepped clock, timed on the wall.
bench::Stats rigLoopPeriod() {
  constexpr int kFrames = 10000;
  constexpr std::int64_t kStart = 1'000'000'000;
  std::vector<rt::ScriptedMessage> script;
  script.push_back({kStart - 1'000'000, io::kProtocolVersion, io::Message{0, io::HelloAck{}}});
  for (std::int64_t k = 0; k < kFrames; ++k) {
    io::SensorFrame f;
    f.board_time_us = static_cast<std::uint32_t>(k * 1000);
    f.flex = {2448, 2448, 0, 0};
    f.pressure = {400, 400, 0, 0};
    script.push_back({kStart + k * 1'000'000 + 300'000, io::kProtocolVersion,
                      io::Message{static_cast<std::uint16_t>(k + 1), f}});
  }
  rt::RigLoopConfig cfg;
  for (int i = 0; i < 2; ++i) {
    cfg.segment[i].flex = {i, 2048, 0.001, -1.0, 2.0};
    cfg.segment[i].pressure = {i, 400, 0.0005, -0.2, 1.6};
    cfg.segment[i].valve = {i, 0, 1365, 4095};
    cfg.segment[i].p_max_bar = 1.5;
  }
  std::vector<double> per_period;
  for (int r = 0; r < 7; ++r) {
    rt::SteppedClock clock(kStart - 2'000'000);
    rt::ReplayTransport link(clock, script);
    rt::LogWriter log("");
    rt::RigLoop loop(link, cfg, log, &clock);
    Hold ctrl;
    std::atomic<bool> stop{false};
    const auto t0 = std::chrono::steady_clock::now();
    loop.run(ctrl, [](double, ReferenceT<2>& ref) { ref.q.setZero(); }, (kFrames - 1) * 1e-3, stop);
    const auto t1 = std::chrono::steady_clock::now();
    per_period.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / loop.summary().periods);
  }
  std::sort(per_period.begin(), per_period.end());
  return {per_period[3], per_period[0], per_period[6]};
}
}  // namespace

// A two-channel SensorFrame as the finger's board sends it.
io::Message fingerFrame() {
  io::SensorFrame f;
  f.board_time_us = 123456;
  f.flex = {1024, 1800, 0, 0};
  f.pressure = {400, 1600, 0, 0};
  return io::Message{42, f};
}

void benchSerialCodec() {
  io::Message msg = fingerFrame();
  std::uint8_t frame[io::kMaxFrame];
  const std::size_t n = io::encodeFrame(msg, frame);
  report("encodeFrame(SensorFrame)", timePerCall([&] {
           ++msg.seq;
           doNotOptimize(io::encodeFrame(msg, frame));
         }));
  io::FrameDecoder dec;
  io::Message out;
  io::encodeFrame(msg, frame);
  report("FrameDecoder: one SensorFrame, byte by byte", timePerCall([&] {
           for (std::size_t i = 0; i < n; ++i) dec.feed(frame[i], out);
           doNotOptimize(out.seq);
         }));
  // The longest frame of the protocol: a hand of 16 channels (82 bytes), serial and CAN.
  io::SensorFrame hand;
  hand.channels = io::kMaxChannels;
  for (int i = 0; i < io::kMaxChannels; ++i) hand.flex[i] = static_cast<std::uint16_t>(1000 + i), hand.pressure[i] = 400;
  io::Message hand_msg{7, hand};
  std::uint8_t hand_frame[io::kMaxFrame];
  const std::size_t hand_n = io::encodeFrame(hand_msg, hand_frame);
  report("encodeFrame(SensorFrame, 16 channels)", timePerCall([&] {
           ++hand_msg.seq;
           doNotOptimize(io::encodeFrame(hand_msg, hand_frame));
         }));
  io::encodeFrame(hand_msg, hand_frame);
  report("FrameDecoder: one 16-channel SensorFrame, byte by byte", timePerCall([&] {
           for (std::size_t i = 0; i < hand_n; ++i) dec.feed(hand_frame[i], out);
           doNotOptimize(out.seq);
         }));
  io::CanFrame can[io::kMaxCanFrames];
  io::CanAssembler assembler;
  report("CAN: 16-channel SensorFrame to 9 frames and assembled", timePerCall([&] {
           ++hand_msg.seq;
           const int k = io::toCanFrames(hand_msg, can);
           for (int i = 0; i < k; ++i) assembler.feed(can[i], out);
           doNotOptimize(out.seq);
         }));
}

void benchPacketPrimitives() {
  std::uint8_t pkt[io::kMaxPacket] = {1, 2, 3};
  report("crc32 over a 27-byte packet", timePerCall([&] {
           ++pkt[0];
           doNotOptimize(io::crc32(pkt, 27));
         }));
  std::uint8_t enc[64];
  report("cobsEncode 31 bytes", timePerCall([&] {
           ++pkt[0];
           doNotOptimize(io::cobsEncode(pkt, 31, enc, sizeof enc));
         }));
}

void benchHostLoop() {
  rt::SpscRing<rt::LogRow> ring(1024);
  rt::LogRow row, got;
  report("SpscRing<LogRow> push + pop (one thread)", timePerCall([&] {
           row.t += 1e-3;
           ring.push(row);
           ring.pop(got);
           doNotOptimize(got.t);
         }));
  rt::FrameAdmission adm(500, 20000);
  std::uint16_t seq = 0;
  std::uint32_t board_us = 0;
  report("FrameAdmission: judge one sensor frame", timePerCall([&] {
           doNotOptimize(adm.sensorFrame(++seq, board_us += 1000, false));
         }));
  report("RigLoop: one period, scripted board, stepped clock", rigLoopPeriod());
}

// false when no pty could be opened.
bool benchPtyRoundTrip() {
  int master, slave;
  if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return false;
  io::makeRaw(slave, 0, "slave");
  auto a = io::SerialTransport::fromFd(master, "master");
  auto b = io::SerialTransport::fromFd(slave, "slave");
  const io::Message msg = fingerFrame();
  io::Message out;
  report("pty round trip: send SensorFrame + receive it", timePerCall(
                                                              [&] {
                                                                a.send(msg);
                                                                b.receive(out, std::chrono::milliseconds(10));
                                                                doNotOptimize(out.seq);
                                                              },
                                                              200, 15));
  return true;
}

int main() {
  benchSerialCodec();
  benchPacketPrimitives();
  benchHostLoop();
  return benchPtyRoundTrip() ? 0 : 1;
}
