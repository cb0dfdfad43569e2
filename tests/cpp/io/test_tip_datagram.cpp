// Tip stream datagram (docs/protocol.md, "Tip stream"): the documented example bytes (taken
// from the spec, computed there with Python's zlib), round trips, and the decoder's refusal
// of every malformed datagram with the right reason.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "softgrip/io/byte_order.hpp"
#include "softgrip/io/crc32.hpp"
#include "softgrip/io/tip_datagram.hpp"

using namespace softgrip::io;
using Bytes = std::vector<std::uint8_t>;

static Bytes hex(const char* s) {
  Bytes b;
  for (; s[0] && s[1]; s += 2) b.push_back(static_cast<std::uint8_t>(std::stoi(std::string(s, 2), nullptr, 16)));
  return b;
}
static Bytes encode(const TipSample& s, std::uint8_t version = kTipStreamVersion) {
  Bytes b(kTipDatagramSize);
  b.resize(encodeTipDatagram(s, b.data(), version));
  return b;
}
static TipReject decode(const Bytes& b, TipSample& out) {
  int version = -1;
  return decodeTipDatagram(b.data(), b.size(), out, version);
}
static void reseal(Bytes& b) { putU32(b.data() + 32, crc32(b.data(), 32)); }

static TipSample exampleValid() {
  TipSample s;
  s.finger = 1, s.status = TipStatus::Valid, s.seq = 7, s.capture_time_us = 1000000;
  s.latency_us = 2500, s.x = 0.0625f, s.y = 0.125f, s.quality_um = 40;
  return s;
}

TEST(TipDatagram, EncodesTheDocumentedExamples) {
  EXPECT_EQ(encode(exampleValid()),
            hex("010100000700000040420f0000000000c40900000000803d0000003e28000000fd8c0862"));
  TipSample lost;
  lost.finger = 0, lost.status = TipStatus::Lost, lost.seq = 8, lost.capture_time_us = 1016667;
  lost.x = 0.05f, lost.y = 0.1f, lost.quality_um = 3;  // stale values: must not be sent
  EXPECT_EQ(encode(lost),
            hex("01000100080000005b830f0000000000000000000000c07f0000c07fffff0000f70102f6"));
}

TEST(TipDatagram, RoundTripsRandomSamples) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<float> pos(-0.3f, 0.3f);
  for (int i = 0; i < 2000; ++i) {
    TipSample s;
    s.finger = static_cast<std::uint8_t>(rng() % kTipFingers);
    s.status = static_cast<TipStatus>(rng() % 3);
    s.seq = static_cast<std::uint32_t>(rng());
    s.capture_time_us = rng();
    s.latency_us = static_cast<std::uint32_t>(rng());
    s.x = pos(rng), s.y = pos(rng);
    s.quality_um = static_cast<std::uint16_t>(rng());
    const Bytes b = encode(s);
    ASSERT_EQ(b.size(), kTipDatagramSize);
    TipSample d;
    ASSERT_EQ(decode(b, d), TipReject::None);
    EXPECT_EQ(d.finger, s.finger);
    EXPECT_EQ(d.status, s.status);
    EXPECT_EQ(d.seq, s.seq);
    EXPECT_EQ(d.capture_time_us, s.capture_time_us);
    EXPECT_EQ(d.latency_us, s.latency_us);
    if (s.valid()) {
      EXPECT_EQ(d.x, s.x);
      EXPECT_EQ(d.y, s.y);
      EXPECT_EQ(d.quality_um, s.quality_um);
    } else {
      EXPECT_TRUE(std::isnan(d.x) && std::isnan(d.y));
      EXPECT_EQ(d.quality_um, kTipNoQuality);
    }
  }
}

TEST(TipDatagram, RefusesUnsendableSamples) {
  TipSample s = exampleValid();
  std::uint8_t buf[kTipDatagramSize];
  s.x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(encodeTipDatagram(s, buf), 0u);
  s = exampleValid(), s.y = std::numeric_limits<float>::infinity();
  EXPECT_EQ(encodeTipDatagram(s, buf), 0u);
  s = exampleValid(), s.finger = kTipFingers;
  EXPECT_EQ(encodeTipDatagram(s, buf), 0u);
  s = exampleValid(), s.status = static_cast<TipStatus>(3);
  EXPECT_EQ(encodeTipDatagram(s, buf), 0u);
}

TEST(TipDatagram, EveryChangedByteIsRejected) {
  const Bytes good = encode(exampleValid());
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int delta : {1, 0x80, 0xFF}) {
      Bytes b = good;
      b[i] = static_cast<std::uint8_t>(b[i] + delta);
      TipSample d;
      EXPECT_EQ(decode(b, d), TipReject::BadCrc) << "byte " << i << " + " << delta;
    }
  }
}

TEST(TipDatagram, WrongSizeIsRejectedBeforeAnythingIsRead) {
  const Bytes good = encode(exampleValid());
  TipSample d;
  for (std::size_t n : {std::size_t{0}, std::size_t{1}, kTipDatagramSize - 1, kTipDatagramSize + 1, std::size_t{1500}}) {
    Bytes b = good;
    b.resize(n, 0);
    EXPECT_EQ(decode(b, d), TipReject::BadLength) << n;
  }
}

TEST(TipDatagram, ForeignVersionIsReportedNotDecoded) {
  const Bytes b = encode(exampleValid(), 2);
  ASSERT_EQ(b.size(), kTipDatagramSize);
  TipSample d;
  d.seq = 99;
  int version = -1;
  EXPECT_EQ(decodeTipDatagram(b.data(), b.size(), d, version), TipReject::ForeignVersion);
  EXPECT_EQ(version, 2);
  EXPECT_EQ(d.seq, 99u);  // untouched
}

TEST(TipDatagram, BadFieldsAreRejectedEvenWithAValidCrc) {
  TipSample d;
  auto expectBadField = [&](void (*mutate)(Bytes&), const char* what) {
    Bytes b = encode(exampleValid());
    mutate(b);
    reseal(b);
    EXPECT_EQ(decode(b, d), TipReject::BadField) << what;
  };
  expectBadField([](Bytes& b) { b[1] = kTipFingers; }, "finger 8");
  expectBadField([](Bytes& b) { b[2] = 3; }, "status 3");
  expectBadField([](Bytes& b) { b[3] = 1; }, "reserved byte");
  expectBadField([](Bytes& b) { b[31] = 1; }, "reserved u16");
  expectBadField([](Bytes& b) { putU32(b.data() + 20, kTipNanBits); }, "valid tip, x NaN");
  expectBadField([](Bytes& b) { putU32(b.data() + 24, 0x7F800000u); }, "valid tip, y inf");
  // status Lost but still carrying the previous position: the stale tip the stream forbids
  expectBadField([](Bytes& b) { b[2] = 1; }, "lost tip with a position");
  expectBadField([](Bytes& b) {
    b[2] = 2;
    putU32(b.data() + 20, kTipNanBits), putU32(b.data() + 24, kTipNanBits);
  }, "rejected tip with a quality");
}
