// Randomised mutation test of the stream decoder over 10^6 frames (run it under
// -DSOFTGRIP_SANITIZE=ON for ASan + UBSan). Law: every delimited chunk is either decoded to
// exactly the message that was encoded (the mutation happened to change nothing) or counted
// as rejected; nothing else ever comes out, and the decoder resynchronises on the next
// valid frame.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "softgrip/io/crc32.hpp"
#include "softgrip/io/frame_codec.hpp"

using namespace softgrip::io;

namespace {
Message randomMessage(std::mt19937& rng) {
  auto u16 = [&] { return static_cast<std::uint16_t>(rng()); };
  Message m;
  m.seq = u16();
  switch (rng() % 7) {
    case 0: m.payload = Hello{u16(), u16()}; break;
    case 1: {
      HelloAck a;
      a.version = u16();
      a.n_flex = static_cast<std::uint8_t>(1 + rng() % kMaxChannels);  // others: refused (test_protocol.cpp)
      a.n_valves = static_cast<std::uint8_t>(1 + rng() % kMaxChannels);
      a.sample_rate_hz = u16();
      m.payload = a;
      break;
    }
    case 2: {
      SensorFrame f;
      f.board_time_us = static_cast<std::uint32_t>(rng());
      f.channels = static_cast<std::uint8_t>(1 + rng() % kMaxChannels);
      for (int k = 0; k < f.channels; ++k) f.flex[k] = u16(), f.pressure[k] = u16();
      f.status = u16() & kStatusDefined;  // reserved bits: refused (test_protocol.cpp)
      m.payload = f;
      break;
    }
    case 3: {
      ValveCommand v;
      v.channels = static_cast<std::uint8_t>(1 + rng() % kMaxChannels);
      for (int k = 0; k < v.channels; ++k) v.valve[k] = u16();
      m.payload = v;
      break;
    }
    case 4: m.payload = Vent{}; break;
    case 5: m.payload = Heartbeat{static_cast<std::uint32_t>(rng()), static_cast<BoardState>(rng() % 4), 0}; break;
    default: m.payload = ErrorReport{u16(), u16()}; break;
  }
  return m;
}

// One of: bit flips, byte replacement, insertion, deletion, truncation, garbage, splice.
std::vector<std::uint8_t> mutate(std::vector<std::uint8_t> f, std::mt19937& rng) {
  f.pop_back();  // work on the body; the delimiter is re-added
  auto pos = [&](std::size_t n) { return n == 0 ? 0 : rng() % n; };
  switch (rng() % 7) {
    case 0:
      for (int k = 1 + rng() % 3; k > 0; --k) f[pos(f.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      break;
    case 1: f[pos(f.size())] = static_cast<std::uint8_t>(rng()); break;
    case 2: f.insert(f.begin() + pos(f.size() + 1), static_cast<std::uint8_t>(rng())); break;
    case 3: f.erase(f.begin() + pos(f.size())); break;
    case 4: f.resize(pos(f.size())); break;
    case 5:
      f.resize(rng() % (2 * kMaxFrame));
      for (auto& b : f) b = static_cast<std::uint8_t>(rng());
      break;
    default: {  // two frames glued together without their delimiter
      std::vector<std::uint8_t> g = f;
      f.insert(f.end(), g.begin(), g.end());
      break;
    }
  }
  f.push_back(0);
  return f;
}
}  // namespace

TEST(DecoderFuzz, EveryMutatedFrameIsRejectedOrDecodedUnchanged) {
  const long n_frames = std::getenv("SOFTGRIP_FUZZ_FRAMES") ? std::atol(std::getenv("SOFTGRIP_FUZZ_FRAMES")) : 1000000;
  std::mt19937 rng(20261213);
  FrameDecoder dec;
  std::uint64_t chunks = 0, identical = 0, valid_sent = 0;
  std::uint8_t buf[kMaxFrame];
  Message out;
  for (long i = 0; i < n_frames; ++i) {
    const Message m = randomMessage(rng);
    const std::size_t n = encodeFrame(m, buf);
    const std::vector<std::uint8_t> good(buf, buf + n);
    const std::vector<std::uint8_t> bad = mutate(good, rng);
    // Independent account of what the decoder must see: the non-empty runs between zeros;
    // only a run equal to the original frame's body may decode (a mutation can insert a
    // delimiter in front of an intact frame).
    const std::vector<std::uint8_t> body(good.begin(), good.end() - 1);
    std::vector<std::uint8_t> chunk;
    bool decoded_here = false;
    for (auto b : bad) {
      const auto r = dec.feed(b, out);
      ASSERT_NE(r, FrameDecoder::Result::ForeignVersion);
      if (b != 0) {
        chunk.push_back(b);
        continue;
      }
      if (chunk.empty()) continue;
      ++chunks;
      const bool intact = chunk == body;
      identical += intact;
      if (r == FrameDecoder::Result::Message) {
        ASSERT_TRUE(intact) << "a mutated frame was accepted (frame " << i << ")";
        ASSERT_TRUE(out == m);
        decoded_here = true;
      } else {
        ASSERT_FALSE(intact) << "an intact frame was rejected (frame " << i << ")";
        ASSERT_EQ(r, FrameDecoder::Result::Rejected);
      }
      chunk.clear();
    }
    (void)decoded_here;
    // then a valid frame: the decoder must be back in sync
    const Message next = randomMessage(rng);
    const std::size_t k = encodeFrame(next, buf);
    FrameDecoder::Result r = FrameDecoder::Result::Incomplete;
    for (std::size_t j = 0; j < k; ++j) r = dec.feed(buf[j], out);
    ASSERT_EQ(r, FrameDecoder::Result::Message) << "no resync after frame " << i;
    ASSERT_TRUE(out == next);
    ++chunks;
    ++valid_sent;
  }
  const DecoderStats& s = dec.stats();
  EXPECT_EQ(s.frames_ok, valid_sent + identical);
  EXPECT_EQ(s.frames_ok + s.frames_rejected, chunks) << "a chunk was neither decoded nor counted";
  std::uint64_t by_reason = 0;
  for (int r = 1; r < static_cast<int>(Reject::Count); ++r) by_reason += s.by_reason[r];
  EXPECT_EQ(by_reason, s.frames_rejected);
  std::printf("[ fuzz ] %ld mutated frames: %llu rejected", n_frames, static_cast<unsigned long long>(s.frames_rejected));
  for (int r = 1; r < static_cast<int>(Reject::Count); ++r)
    std::printf(", %s %llu", rejectName(static_cast<Reject>(r)), static_cast<unsigned long long>(s.by_reason[r]));
  std::printf(", unchanged %llu\n", static_cast<unsigned long long>(identical));
}

// Structure-aware mutations that keep the CRC valid (header fields, payload bytes, payload
// length, the channel count of a SensorFrame or ValveCommand), so that the checks behind the
// CRC are exercised too. Law: a frame is accepted only
// if re-encoding the decoded message gives back exactly the same bytes (the decoder accepts
// nothing the encoder would not produce); everything else is counted as rejected.
TEST(DecoderFuzz, CrcValidMutationsAreAcceptedOnlyInCanonicalForm) {
  const long n_frames = std::getenv("SOFTGRIP_FUZZ_FRAMES") ? std::atol(std::getenv("SOFTGRIP_FUZZ_FRAMES")) : 1000000;
  std::mt19937 rng(7);
  FrameDecoder dec;
  std::uint8_t buf[kMaxFrame], pkt[kMaxFrame], out_frame[kMaxFrame];
  std::uint64_t accepted = 0, chunks = 0;
  Message out;
  for (long i = 0; i < n_frames; ++i) {
    const std::size_t n = encodeFrame(randomMessage(rng), buf);
    std::vector<std::uint8_t> p(pkt, pkt + cobsDecode(buf, n - 1, pkt, sizeof(pkt)));
    p.resize(p.size() - 4);  // drop the CRC, mutate, append a fresh one
    const std::size_t count_at = p[1] == 0x10 ? 5 + 6 : 5;  // a SensorFrame's / ValveCommand's channel count
    switch (rng() % 6) {
      case 0: p[1] = static_cast<std::uint8_t>(rng()); break;                   // type
      case 1: p[4] = static_cast<std::uint8_t>(rng() % (kMaxPayload + 10)); break;  // length byte
      case 2: p.resize(5 + rng() % (kMaxPayload + 8)); break;                   // payload size
      case 5:  // the channel count (of the other types: some payload byte)
        if (p.size() > count_at) p[count_at] = static_cast<std::uint8_t>(rng() % (kMaxChannels + 4));
        break;
      case 3:  // a payload byte
        if (p.size() > 5) p[5 + rng() % (p.size() - 5)] ^= static_cast<std::uint8_t>(1 + rng() % 255);
        break;
      default: p[1] = static_cast<std::uint8_t>(rng()), p[4] = static_cast<std::uint8_t>(p.size() - 5); break;
    }
    if (p.size() < 5) p.resize(5);
    const std::uint32_t c = crc32(p.data(), p.size());
    for (int k = 0; k < 4; ++k) p.push_back(static_cast<std::uint8_t>(c >> (8 * k)));
    std::vector<std::uint8_t> f(cobsMaxEncodedSize(p.size()) + 1);
    f.resize(cobsEncode(p.data(), p.size(), f.data(), f.size()));
    f.push_back(0);
    ++chunks;
    FrameDecoder::Result r = FrameDecoder::Result::Incomplete;
    for (auto b : f) r = dec.feed(b, out);
    ASSERT_NE(r, FrameDecoder::Result::Incomplete);
    ASSERT_NE(r, FrameDecoder::Result::ForeignVersion);
    if (r == FrameDecoder::Result::Message) {
      ++accepted;
      const std::size_t m = encodeFrame(out, out_frame);
      ASSERT_EQ(std::vector<std::uint8_t>(out_frame, out_frame + m), f) << "non-canonical frame accepted";
    }
  }
  const DecoderStats& s = dec.stats();
  EXPECT_EQ(s.frames_ok, accepted);
  EXPECT_EQ(s.frames_ok + s.frames_rejected, chunks);
  EXPECT_GT(s.by_reason[int(Reject::UnknownType)], 0u);
  EXPECT_GT(s.by_reason[int(Reject::BadLength)], 0u);
  EXPECT_GT(s.by_reason[int(Reject::BadField)], 0u);
  std::printf("[ fuzz ] %ld CRC-valid mutations: %llu accepted (canonical), %llu rejected", n_frames,
              static_cast<unsigned long long>(accepted), static_cast<unsigned long long>(s.frames_rejected));
  for (int r = 1; r < static_cast<int>(Reject::Count); ++r)
    std::printf(", %s %llu", rejectName(static_cast<Reject>(r)), static_cast<unsigned long long>(s.by_reason[r]));
  std::printf("\n");
}
