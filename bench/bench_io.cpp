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
#include "softgrip/io/frame_codec.hpp"
#include "softgrip/io/serial_transport.hpp"
#include "softgrip/rt/log_writer.hpp"
#include "softgrip/rt/spsc_ring.hpp"
#include "timing.hpp"

using namespace softgrip;
using bench::doNotOptimize;
using bench::report;
using bench::timePerCall;

int main() {
  io::SensorFrame f;
  f.board_time_us = 123456;
  f.flex = {1024, 1800, 0, 0};
  f.pressure = {400, 1600, 0, 0};
  io::Message msg{42, f};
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
  rt::SpscRing<rt::LogRow> ring(1024);
  rt::LogRow row, got;
  report("SpscRing<LogRow> push + pop (one thread)", timePerCall([&] {
           row.t += 1e-3;
           ring.push(row);
           ring.pop(got);
           doNotOptimize(got.t);
         }));

  int master, slave;
  if (openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return 1;
  io::makeRaw(slave, 0, "slave");
  auto a = io::SerialTransport::fromFd(master, "master");
  auto b = io::SerialTransport::fromFd(slave, "slave");
  report("pty round trip: send SensorFrame + receive it", timePerCall(
                                                              [&] {
                                                                a.send(msg);
                                                                b.receive(out, std::chrono::milliseconds(10));
                                                                doNotOptimize(out.seq);
                                                              },
                                                              200, 15));
  return 0;
}
