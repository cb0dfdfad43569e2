// Wire protocol: COBS against the published examples (Cheshire & Baker; the Wikipedia
// table), CRC-32 against its check value, encode/decode round trips, and the decoder's
// refusal of every malformed frame with the right reason.
#include <gtest/gtest.h>

#include <algorithm>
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

static std::vector<Message> sampleMessages() {
  SensorFrame sf;
  sf.board_time_us = 0xDEADBEEF;
  sf.flex = {1, 2000, 4095, 65535};
  sf.pressure = {0, 300, 0x1234, 0xFF00};
  sf.status = kValvesVented;
  SensorFrame one = sf, hand = sf;  // the smallest and the largest board
  one.channels = 1;
  hand.channels = kMaxChannels;
  for (int i = 0; i < kMaxChannels; ++i) hand.flex[i] = static_cast<std::uint16_t>(1000 + i), hand.pressure[i] = static_cast<std::uint16_t>(i);
  ValveCommand vc;
  vc.valve = {0, 1, 0x0F0F, 4095};
  ValveCommand vc16 = vc;
  vc16.channels = kMaxChannels;
  vc16.valve[15] = 0xABCD;
  HelloAck ack, named;
  ack.sample_rate_hz = 1000;
  ack.n_valves = kMaxChannels;
  named.setTarget("abcdefghijklmnopqrstuvwx");  // the longest name, 24 characters
  return {Message{0, Hello{}},         Message{1, ack},  Message{4, named},
          Message{0xFFFF, sf},         Message{2, one},  Message{3, hand},
          Message{7, vc},              Message{11, vc16},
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
  // docs/protocol.md: version, type, seq u16, len, then time u32, status u16, channels u8,
  // flex[channels] u16, pressure[channels] u16, crc32.
  SensorFrame sf;
  sf.board_time_us = 0x04030201;
  sf.channels = 3;
  sf.flex = {0x0A0B, 0, 0x0E0F, 0x7777};  // (channel 3 is not carried)
  sf.pressure = {0, 0, 0x0C0D, 0x7777};
  sf.status = kAdcOverrun | kReadingInvalid;  // 0x0005 (bits 3-15 are reserved)
  std::uint8_t frame[kMaxFrame], pkt[kMaxFrame];
  const std::size_t n = encodeFrame(Message{0x3412, sf}, frame);
  const long m = cobsDecode(frame, n - 1, pkt, sizeof(pkt));
  ASSERT_EQ(m, 5 + 7 + 4 * 3 + 4);
  EXPECT_EQ(pkt[0], 3);  // version 3
  EXPECT_EQ(pkt[1], 0x10);
  EXPECT_EQ(pkt[2], 0x12);
  EXPECT_EQ(pkt[3], 0x34);
  EXPECT_EQ(pkt[4], 19);
  EXPECT_EQ(pkt[5], 0x01);
  EXPECT_EQ(pkt[8], 0x04);
  EXPECT_EQ(pkt[9], 0x05);   // status
  EXPECT_EQ(pkt[10], 0x00);
  EXPECT_EQ(pkt[11], 3);     // channels
  EXPECT_EQ(pkt[12], 0x0B);  // flex[0]
  EXPECT_EQ(pkt[13], 0x0A);
  EXPECT_EQ(pkt[16], 0x0F);  // flex[2]
  EXPECT_EQ(pkt[17], 0x0E);
  EXPECT_EQ(pkt[22], 0x0D);  // pressure[2]
  EXPECT_EQ(pkt[23], 0x0C);
  EXPECT_EQ(getU32(pkt + 24), crc32(pkt, 24));
}

TEST(FrameCodec, ValveCommandLayoutCarriesItsChannelCount) {
  ValveCommand vc;
  vc.channels = 2;
  vc.valve = {0x0102, 0x0304, 0x0506, 0};
  std::uint8_t frame[kMaxFrame], pkt[kMaxFrame];
  const std::size_t n = encodeFrame(Message{1, vc}, frame);
  ASSERT_EQ(cobsDecode(frame, n - 1, pkt, sizeof(pkt)), 5 + 1 + 2 * 2 + 4);
  EXPECT_EQ(pkt[4], 5);
  EXPECT_EQ(pkt[5], 2);
  EXPECT_EQ(getU16(pkt + 6), 0x0102);
  EXPECT_EQ(getU16(pkt + 8), 0x0304);
}

TEST(FrameCodec, TheLongestFrameIsASixteenChannelSensorFrame) {
  // docs/protocol.md, "overlong": 5 + 71 + 4 = 80 bytes of packet, 82 of frame.
  EXPECT_EQ(kMaxPayload, 71u);
  EXPECT_EQ(kMaxPacket, 80u);
  EXPECT_EQ(kMaxFrame, 82u);
  std::size_t longest = 0;
  for (std::uint8_t t = 0; t < 0xFF; ++t) longest = std::max(longest, maxPayloadSize(t));
  EXPECT_EQ(longest, kMaxPayload);
  SensorFrame sf;
  sf.channels = kMaxChannels;
  sf.flex.fill(0xFFFF);
  sf.pressure.fill(0xFFFF);
  sf.board_time_us = 0xFFFFFFFF;
  sf.status = kStatusDefined;
  std::uint8_t f[kMaxFrame];
  const std::size_t n = encodeFrame(Message{0xFFFF, sf}, f);
  EXPECT_LE(n, kMaxFrame);
  FrameDecoder d;
  Message out;
  FrameDecoder::Result r = FrameDecoder::Result::Incomplete;
  for (std::size_t i = 0; i < n; ++i) r = d.feed(f[i], out);
  EXPECT_EQ(r, FrameDecoder::Result::Message);
  // the bound is the buffer's: kMaxFrame bytes before the delimiter are decoded (and fail
  // later), one more is overlong
  Bytes at(kMaxFrame, 0x11), over(kMaxFrame + 1, 0x11);
  at.push_back(0);
  over.push_back(0);
  feedAll(d, at);
  EXPECT_EQ(d.stats().by_reason[int(Reject::Overlong)], 0u);
  feedAll(d, over);
  EXPECT_EQ(d.stats().by_reason[int(Reject::Overlong)], 1u);
}

TEST(FrameCodec, ChannelCountsOutside1To16AreNotEncoded) {
  std::uint8_t f[kMaxFrame];
  for (int c : {0, kMaxChannels + 1, 255}) {
    SensorFrame sf;
    sf.channels = static_cast<std::uint8_t>(c);
    ValveCommand vc;
    vc.channels = static_cast<std::uint8_t>(c);
    EXPECT_EQ(encodeFrame(Message{0, sf}, f), 0u) << c;
    EXPECT_EQ(encodeFrame(Message{0, vc}, f), 0u) << c;
  }
}

TEST(FrameCodec, DecoderNeverTrustsTheLengthField) {
  FrameDecoder d;
  // len byte claims 23 (a 4-channel frame) but only 8 payload bytes follow (CRC valid over what was sent)
  Bytes p{kProtocolVersion, 0x10, 0, 0, 23, 1, 2, 3, 4, 0, 0, 4, 8};
  EXPECT_EQ(feedAll(d, frameOf(p)), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 1u);
  // len agrees with the bytes but not with the size the channel count (4) implies
  Bytes q{kProtocolVersion, 0x10, 0, 0, 8, 1, 2, 3, 4, 0, 0, 4, 8};
  EXPECT_EQ(feedAll(d, frameOf(q)), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 2u);
  // a fixed-size type with a consistent len but the wrong size
  EXPECT_EQ(feedAll(d, frameOf({kProtocolVersion, 0x30, 0, 0, 2, 0, 0})), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 3u);
  // a variable type too short to hold its channel count
  EXPECT_EQ(feedAll(d, frameOf({kProtocolVersion, 0x10, 0, 0, 3, 1, 2, 3})), FrameDecoder::Result::Rejected);
  EXPECT_EQ(feedAll(d, frameOf({kProtocolVersion, 0x20, 0, 0, 0})), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 5u);
}

// A packet of a SensorFrame / ValveCommand saying it carries `count` channels, with
// `carried` channels of counts actually present (len consistent with what was sent).
static Bytes variablePacket(std::uint8_t type, int count, int carried) {
  Bytes p{kProtocolVersion, type, 0, 0, 0};
  if (type == 0x10) p.insert(p.end(), {1, 0, 0, 0, 0, 0});  // time, status
  p.push_back(static_cast<std::uint8_t>(count));
  for (int i = 0; i < carried * (type == 0x10 ? 2 : 1); ++i) p.insert(p.end(), {0x34, 0x12});
  p[4] = static_cast<std::uint8_t>(p.size() - 5);
  return p;
}

TEST(FrameCodec, ChannelCountAbove16IsABadFieldAndOneDisagreeingWithLenABadLength) {
  for (std::uint8_t type : {std::uint8_t{0x10}, std::uint8_t{0x20}}) {
    FrameDecoder d;
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 17, 16))), FrameDecoder::Result::Rejected);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 0, 0))), FrameDecoder::Result::Rejected);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 255, 1))), FrameDecoder::Result::Rejected);
    EXPECT_EQ(d.stats().by_reason[int(Reject::BadField)], 3u) << int(type);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 5, 4))), FrameDecoder::Result::Rejected);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 4, 5))), FrameDecoder::Result::Rejected);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 16, 15))), FrameDecoder::Result::Rejected);
    EXPECT_EQ(d.stats().by_reason[int(Reject::BadLength)], 3u) << int(type);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 16, 16))), FrameDecoder::Result::Message);
    EXPECT_EQ(feedAll(d, frameOf(variablePacket(type, 1, 1))), FrameDecoder::Result::Message);
  }
  // 17 channels of sensor counts do not fit the frame buffer: refused before decoding
  FrameDecoder d;
  EXPECT_EQ(feedAll(d, frameOf(variablePacket(0x10, 17, 17))), FrameDecoder::Result::Rejected);
  EXPECT_EQ(d.stats().by_reason[int(Reject::Overlong)], 1u);
}

TEST(FrameCodec, HelloAckWithAChannelCountOutside1To16IsABadField) {
  for (int k = 2; k <= 4; ++k)
    for (int c : {0, 17}) {
      Bytes p{kProtocolVersion, 0x02, 0, 0, 9, 3, 0, 4, 4, 4, 0, 0xE8, 0x03, 0};
      p[5 + k] = static_cast<std::uint8_t>(c);
      FrameDecoder d;
      EXPECT_EQ(feedAll(d, frameOf(p)), FrameDecoder::Result::Rejected);
      EXPECT_EQ(d.stats().by_reason[int(Reject::BadField)], 1u) << k << " " << c;
    }
}

// docs/protocol.md's layout, written byte by byte: the fixed 9 bytes, then the target.
TEST(FrameCodec, HelloAckCarriesTheBoardsTargetAfterItsLength) {
  const Bytes p{kProtocolVersion, 0x02, 7, 0, 13, 3, 0, 6, 5, 4, 0, 0xE8, 0x03, 4, 'm', 'p', 's', '2'};
  FrameDecoder d;
  Message m;
  for (std::uint8_t b : frameOf(p)) d.feed(b, m);
  ASSERT_EQ(d.stats().frames_ok, 1u);
  const auto& a = std::get<HelloAck>(m.payload);
  EXPECT_EQ(a.targetName(), "mps2");
  EXPECT_EQ(m.seq, 7);
  EXPECT_EQ(int(a.n_flex) * 100 + a.n_pressure * 10 + a.n_valves, 654);
  EXPECT_EQ(a.sample_rate_hz, 1000);
}

TEST(FrameCodec, AHelloAckTargetTooLongUnprintableOrMiscountedIsRefused) {
  auto ack = [](std::uint8_t n, const std::string& t) {
    Bytes p{kProtocolVersion, 0x02, 0, 0, static_cast<std::uint8_t>(9 + t.size()), 3, 0, 4, 4, 4, 0, 0xE8, 0x03, n};
    p.insert(p.end(), t.begin(), t.end());
    return p;
  };
  const std::pair<Bytes, Reject> cases[] = {
      {ack(25, std::string(25, 'a')), Reject::BadField},  // longer than 24
      {ack(3, "a b"), Reject::BadField},                   // a space
      {ack(2, "a\x7f"), Reject::BadField},                // DEL
      {ack(2, "\xc3\xa9"), Reject::BadField},             // not ASCII
      {ack(3, "ab"), Reject::BadLength},                   // says 3, carries 2
      {ack(1, "ab"), Reject::BadLength},
  };
  for (const auto& [p, why] : cases) {
    FrameDecoder d;
    EXPECT_EQ(feedAll(d, frameOf(p)), FrameDecoder::Result::Rejected);
    EXPECT_EQ(d.stats().by_reason[int(why)], 1u) << p.size();
  }
  HelloAck a;
  EXPECT_FALSE(a.setTarget(std::string(25, 'a')));
  EXPECT_FALSE(a.setTarget("two words"));
  EXPECT_TRUE(a.targetName().empty());  // a refused name leaves the target as it was
  a.target.fill('a');  // 25 characters and no NUL: not encodable
  EXPECT_FALSE(encodable(a));
}

// A v2 board's HelloAck (8 bytes, no target) under version byte 2: refused by its version
// before its layout is read, so the host can name the board's version.
TEST(FrameCodec, AVersion2HelloAckIsReportedAsForeignNotDecoded) {
  FrameDecoder d;
  EXPECT_EQ(feedAll(d, frameOf({2, 0x02, 0, 0, 8, 2, 0, 4, 4, 4, 0, 0xE8, 0x03})), FrameDecoder::Result::ForeignVersion);
  EXPECT_EQ(d.stats().last_foreign_version, 2);
}

TEST(FrameCodec, AVersion1FrameIsReportedAsForeignNotDecoded) {
  // A v1 board's SensorFrame: 22 bytes, time, flex[4], pressure[4], status (no channel count).
  Bytes p{1, 0x10, 0, 0, 22};
  for (int i = 0; i < 22; ++i) p.push_back(static_cast<std::uint8_t>(i + 1));
  FrameDecoder d;
  EXPECT_EQ(feedAll(d, frameOf(p)), FrameDecoder::Result::ForeignVersion);
  EXPECT_EQ(d.stats().last_foreign_version, 1);
  EXPECT_EQ(d.stats().frames_ok + d.stats().frames_rejected, 0u);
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
  // docs/protocol.md: status bits 3-15 are reserved (0); a CRC-valid frame with one of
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
