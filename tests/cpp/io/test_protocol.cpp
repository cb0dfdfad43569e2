// Wire protocol: COBS against the published examples (Cheshire & Baker; the Wikipedia
// table), CRC-32 against its check value, encode/decode round trips, and the decoder's
// refusal of every malformed frame with the right reason.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "softgrip/io/byte_order.hpp"
#include "softgrip/io/cobs.hpp"
#include "softgrip/io/crc32.hpp"
#include "softgrip/io/frame_codec.hpp"

using namespace softgrip::io;
using Bytes = std::vector<std::uint8_t>;

static Bytes cobs(const Bytes& in) {
  Bytes out(cobsMaxEncodedSize(in.size()));
  out.resize(cobsEncode(in.data(), in.size(), out.data(), out.size()));
  return out;
}
static Bytes range(int from, int to) {
  Bytes b;
  for (int i = from; i <= to; ++i) b.push_back(static_cast<std::uint8_t>(i));
  return b;
}

TEST(Cobs, EncodesThePublishedExamples) {
  EXPECT_EQ(cobs({0x00}), (Bytes{0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x00}), (Bytes{0x01, 0x01, 0x01}));
  EXPECT_EQ(cobs({0x00, 0x11, 0x00}), (Bytes{0x01, 0x02, 0x11, 0x01}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x00, 0x33}), (Bytes{0x03, 0x11, 0x22, 0x02, 0x33}));
  EXPECT_EQ(cobs({0x11, 0x22, 0x33, 0x44}), (Bytes{0x05, 0x11, 0x22, 0x33, 0x44}));
  EXPECT_EQ(cobs({0x11, 0x00, 0x00, 0x00}), (Bytes{0x02, 0x11, 0x01, 0x01, 0x01}));
  Bytes e8{0xFF};
  for (auto b : range(1, 254)) e8.push_back(b);
  EXPECT_EQ(cobs(range(1, 254)), e8);
  Bytes e9{0x01, 0xFF};
  for (auto b : range(1, 254)) e9.push_back(b);
  EXPECT_EQ(cobs(range(0, 254)), e9);
  Bytes e10{0xFF};
  for (auto b : range(1, 254)) e10.push_back(b);
  e10.push_back(0x02);
  e10.push_back(0xFF);
  EXPECT_EQ(cobs(range(1, 255)), e10);
}

TEST(Cobs, DecodeInvertsEncodeAndOutputHasNoZero) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 2000; ++trial) {
    Bytes in(rng() % 600);
    for (auto& b : in) b = (rng() % 4 == 0) ? 0 : static_cast<std::uint8_t>(rng());
    const Bytes enc = cobs(in);
    ASSERT_LE(enc.size(), cobsMaxEncodedSize(in.size()));
    for (auto b : enc) ASSERT_NE(b, 0);
    Bytes dec(in.size() + 1);
    const long n = cobsDecode(enc.data(), enc.size(), dec.data(), dec.size());
    ASSERT_EQ(n, static_cast<long>(in.size()));
    dec.resize(n);
    ASSERT_EQ(dec, in);
  }
}

TEST(Cobs, DecodeRejectsZeroBytesAndCodesPastTheEnd) {
  std::uint8_t out[16];
  const Bytes zero{0x02, 0x00};
  EXPECT_LT(cobsDecode(zero.data(), zero.size(), out, sizeof(out)), 0);
  const Bytes past{0x05, 0x11, 0x22};
  EXPECT_LT(cobsDecode(past.data(), past.size(), out, sizeof(out)), 0);
  const Bytes ok{0x03, 0x11, 0x22};
  EXPECT_LT(cobsDecode(ok.data(), ok.size(), out, 1), 0);  // does not fit
}

TEST(Crc32, MatchesTheCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

static std::vector<Message> sampleMessages() {
  SensorFrame sf;
  sf.board_time_us = 0xDEADBEEF;
  sf.flex = {1, 2000, 4095, 65535};
  sf.pressure = {0, 300, 0x1234, 0xFF00};
  sf.status = kValvesVented;
  ValveCommand vc;
  vc.valve = {0, 1, 0x0F0F, 4095};
  HelloAck ack;
  ack.sample_rate_hz = 1000;
  return {Message{0, Hello{}},         Message{1, ack},
          Message{0xFFFF, sf},         Message{7, vc},
          Message{8, Vent{}},          Message{9, Heartbeat{123456, BoardState::Streaming, 3}},
          Message{10, ErrorReport{42, 1}}};
}

TEST(FrameCodec, RoundTripsEveryMessageType) {
  FrameDecoder dec;
  for (const Message& m : sampleMessages()) {
    std::uint8_t frame[kMaxFrame];
    const std::size_t n = encodeFrame(m, frame);
    ASSERT_LE(n, kMaxFrame);
    EXPECT_EQ(frame[n - 1], 0);
    Message out;
    FrameDecoder::Result r = FrameDecoder::Result::Incomplete;
    for (std::size_t i = 0; i < n; ++i) {
      r = dec.feed(frame[i], out);
      if (i + 1 < n) ASSERT_EQ(r, FrameDecoder::Result::Incomplete);
    }
    ASSERT_EQ(r, FrameDecoder::Result::Message) << typeName(static_cast<std::uint8_t>(typeOf(m.payload)));
    EXPECT_TRUE(out == m);
  }
  EXPECT_EQ(dec.stats().frames_rejected, 0u);
}

TEST(FrameCodec, SensorFrameLayoutIsLittleEndianAtDocumentedOffsets) {
  // docs/protocol.md: version, type, seq u16, len, then time u32, flex[4] u16, pressure[4] u16,
  // status u16, crc32.
  SensorFrame sf;
  sf.board_time_us = 0x04030201;
  sf.flex = {0x0A0B, 0, 0, 0};
  sf.pressure = {0, 0, 0, 0x0C0D};
  sf.status = kAdcOverrun | kReadingInvalid;  // 0x0005 (bits 3-15 are reserved)
  std::uint8_t frame[kMaxFrame], pkt[kMaxFrame];
  const std::size_t n = encodeFrame(Message{0x3412, sf}, frame);
  const long m = cobsDecode(frame, n - 1, pkt, sizeof(pkt));
  ASSERT_EQ(m, 5 + 22 + 4);
  EXPECT_EQ(pkt[0], kProtocolVersion);
  EXPECT_EQ(pkt[1], 0x10);
  EXPECT_EQ(pkt[2], 0x12);
  EXPECT_EQ(pkt[3], 0x34);
  EXPECT_EQ(pkt[4], 22);
  EXPECT_EQ(pkt[5], 0x01);
  EXPECT_EQ(pkt[8], 0x04);
  EXPECT_EQ(pkt[9], 0x0B);
  EXPECT_EQ(pkt[10], 0x0A);
  EXPECT_EQ(pkt[23], 0x0D);
  EXPECT_EQ(pkt[24], 0x0C);
  EXPECT_EQ(pkt[25], 0x05);
  EXPECT_EQ(pkt[26], 0x00);
  EXPECT_EQ(getU32(pkt + 27), crc32(pkt, 27));
}

// Builds a frame from a hand-made packet (valid CRC unless told otherwise).
static Bytes frameOf(Bytes pkt, bool fix_crc = true) {
  if (fix_crc) {
    const std::uint32_t c = crc32(pkt.data(), pkt.size());
    for (int i = 0; i < 4; ++i) pkt.push_back(static_cast<std::uint8_t>(c >> (8 * i)));
  }
  Bytes f = cobs(pkt);
  f.push_back(0);
  return f;
}
static FrameDecoder::Result feedAll(FrameDecoder& d, const Bytes& f) {
  Message m;
  FrameDecoder::Result r = FrameDecoder::Result::Incomplete;
  for (auto b : f) r = d.feed(b, m);
  return r;
}

TEST(FrameCodec, DecoderNeverTrustsTheLengthField) {
  FrameDecoder d;
  // len byte claims 22 but only 8 payload bytes follow (CRC valid over what was sent)
  Bytes p{kProtocolVersion, 0x10, 0, 0, 22, 1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_EQ(feedAll(d, frameOf(p)), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 1u);
  // len agrees with the bytes but not with the type's fixed size
  Bytes q{kProtocolVersion, 0x10, 0, 0, 8, 1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_EQ(feedAll(d, frameOf(q)), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 2u);
}

TEST(FrameCodec, DecoderRejectsEachMalformationWithItsReason) {
  FrameDecoder d;
  EXPECT_EQ(feedAll(d, frameOf({kProtocolVersion, 0x7E, 0, 0, 0})), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::UnknownType)], 1u);
  EXPECT_EQ(feedAll(d, frameOf({kProtocolVersion, 0x21, 0, 0, 0, 0, 0, 0, 0}, false)), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadCrc)], 1u);
  EXPECT_EQ(feedAll(d, frameOf({1, 2, 3}, false)), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::TooShort)], 1u);
  EXPECT_EQ(feedAll(d, {0x05, 0x11, 0x00}), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadCobs)], 1u);
  EXPECT_EQ(feedAll(d, frameOf({kProtocolVersion, 0x30, 0, 0, 6, 0, 0, 0, 0, 9, 0})), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadField)], 1u);  // board state 9 does not exist
  Bytes longf(500, 0x11);
  longf.push_back(0);
  EXPECT_EQ(feedAll(d, longf), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::Overlong)], 1u);
  EXPECT_EQ(d.stats().frames_rejected, 6u);
  // and it resynchronises: the next good frame decodes
  std::uint8_t f[kMaxFrame];
  const std::size_t n = encodeFrame(Message{5, Vent{}}, f);
  EXPECT_EQ(feedAll(d, Bytes(f, f + n)), FrameDecoder::Result::Message);
}

TEST(FrameCodec, ForeignVersionIsReportedNotDecoded) {
  FrameDecoder d;
  std::uint8_t f[kMaxFrame];
  const std::size_t n = encodeFrame(Message{1, HelloAck{}}, f, kProtocolVersion + 1);
  EXPECT_EQ(feedAll(d, Bytes(f, f + n)), FrameDecoder::Result::ForeignVersion);
  EXPECT_EQ(d.stats().last_foreign_version, kProtocolVersion + 1);
  EXPECT_EQ(d.stats().frames_ok, 0u);
}

TEST(FrameCodec, SensorFrameWithAReservedStatusBitIsABadField) {
  // docs/protocol.md: status bits 3-15 are 0 in version 1; a CRC-valid frame with one of
  // them set is refused as "bad field", not passed on with a meaning nobody defined.
  for (int bit = 3; bit < 16; ++bit) {
    SensorFrame sf;
    sf.status = static_cast<std::uint16_t>(1u << bit);
    std::uint8_t frame[kMaxFrame];
    const std::size_t n = encodeFrame(Message{7, sf}, frame);
    FrameDecoder dec;
    Message out;
    FrameDecoder::Result r = FrameDecoder::Result::Incomplete;
    for (std::size_t i = 0; i < n; ++i) r = dec.feed(frame[i], out);
    EXPECT_EQ(r, FrameDecoder::Result::Rejected) << "bit " << bit;
    EXPECT_EQ(dec.stats().by_reason[static_cast<int>(Reject::BadField)], 1u) << "bit " << bit;
  }
}
