// io::TipReceiver on real UDP sockets over loopback: what it accepts, what it counts and
// drops (malformed, foreign version, foreign finger, late or repeated frames), and that the
// newest valid tip survives a later invalid one. The datagrams are built with the codec and
// then broken byte by byte, so a receiver that skipped a check would accept one of them.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include "softgrip/io/errors.hpp"
#include "softgrip/io/tip_receiver.hpp"

using namespace softgrip::io;

namespace {

class Sender {
 public:
  explicit Sender(int port) : fd_(::socket(AF_INET, SOCK_DGRAM, 0)) {
    addr_.sin_family = AF_INET;
    addr_.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &addr_.sin_addr);
  }
  ~Sender() { ::close(fd_); }
  void bytes(const std::vector<std::uint8_t>& b) {
    ASSERT_EQ(::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<sockaddr*>(&addr_), sizeof(addr_)),
              static_cast<ssize_t>(b.size()));
  }
  void tip(const TipSample& s, std::uint8_t version = kTipStreamVersion) { bytes(encode(s, version)); }
  static std::vector<std::uint8_t> encode(const TipSample& s, std::uint8_t version = kTipStreamVersion) {
    std::vector<std::uint8_t> b(kTipDatagramSize);
    b.resize(encodeTipDatagram(s, b.data(), version));
    return b;
  }

 private:
  int fd_;
  sockaddr_in addr_{};
};

TipSample validTip(std::uint32_t seq, float x = 0.06f, std::uint8_t finger = 0) {
  TipSample s;
  s.finger = finger, s.status = TipStatus::Valid, s.seq = seq, s.capture_time_us = 1000 * seq;
  s.x = x, s.y = 0.1f, s.quality_um = 30;
  return s;
}

// Loopback delivery is immediate but not synchronous with sendto's return: poll until the
// expected number of datagrams has been read (a lost datagram fails the count; the 30 s only
// keep a lost one from hanging the suite, a host stall cannot reach them).
// now_us < 0: judged against this host's clock; else against the clock reading given.
void pollUntil(TipReceiver& rx, std::uint64_t received, std::int64_t now_us = -1) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (rx.counts().received < received && std::chrono::steady_clock::now() < until) {
    if (now_us < 0) rx.poll(); else rx.poll(now_us);
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  ASSERT_EQ(rx.counts().received, received);
}

}  // namespace

// A tip stamped ahead of the host's clock by more than kTipMaxLeadUs is refused and counted,
// and displaces nothing: the newest valid tip stays the last honest one (so it grows old and
// the loop's tip watchdog fires), while one at the tolerance is still taken.
TEST(TipReceiver, RefusesATipFromTheFutureAndKeepsTheLastHonestOne) {
  TipReceiver rx("127.0.0.1:0");
  Sender tx(rx.port());
  const std::int64_t now = 50'000'000;  // the host clock poll() is given [us]
  auto at = [](std::uint32_t seq, std::int64_t t_us) {
    TipSample s = validTip(seq);
    s.capture_time_us = static_cast<std::uint64_t>(t_us);
    return s;
  };
  tx.tip(at(1, now - 30'000));
  tx.tip(at(2, now + 20'000'000));           // 20 s ahead
  tx.tip(at(3, now + kTipMaxLeadUs + 1));    // just beyond the tolerance
  pollUntil(rx, 3, now);
  EXPECT_EQ(rx.counts().from_future, 2u);
  EXPECT_EQ(rx.counts().accepted, 1u);
  EXPECT_EQ(rx.newestValid().seq, 1u);
  tx.tip(at(4, now + kTipMaxLeadUs));        // at the tolerance
  pollUntil(rx, 4, now);
  EXPECT_EQ(rx.counts().from_future, 2u);
  EXPECT_EQ(rx.newestValid().seq, 4u);
}

TEST(TipReceiver, AcceptsAValidTipAndKeepsItsFields) {
  TipReceiver rx("127.0.0.1:0");
  ASSERT_GT(rx.port(), 0);
  EXPECT_FALSE(rx.poll());
  EXPECT_FALSE(rx.hasSample());
  Sender tx(rx.port());
  tx.tip(validTip(5, 0.0625f));
  pollUntil(rx, 1);
  ASSERT_TRUE(rx.hasValid());
  EXPECT_EQ(rx.newest().seq, 5u);
  EXPECT_EQ(rx.newest().capture_time_us, 5000u);
  EXPECT_EQ(rx.newest().x, 0.0625f);  // exactly representable: the float travels bit for bit
  EXPECT_EQ(rx.counts().accepted, 1u);
  EXPECT_EQ(rx.counts().dropped(), 0u);
}

TEST(TipReceiver, MalformedAndForeignDatagramsAreCountedAndDropped) {
  TipReceiver rx("127.0.0.1:0", 0);
  Sender tx(rx.port());
  tx.tip(validTip(10, 0.05f));
  std::vector<std::uint8_t> bad_crc = Sender::encode(validTip(11, 0.9f));
  bad_crc[20] ^= 0x01;  // one bit of x
  tx.bytes(bad_crc);
  std::vector<std::uint8_t> shorter = Sender::encode(validTip(12, 0.9f));
  shorter.pop_back();
  tx.bytes(shorter);
  std::vector<std::uint8_t> longer = Sender::encode(validTip(13, 0.9f));
  longer.push_back(0);
  tx.bytes(longer);
  tx.tip(validTip(14, 0.9f), 2);               // CRC-valid, version 2
  tx.tip(validTip(15, 0.9f, 1));               // the other finger
  tx.tip(validTip(9, 0.9f));                   // an older frame arriving late
  tx.tip(validTip(10, 0.9f));                  // the same frame again
  pollUntil(rx, 8);
  const TipReceiverCounts& c = rx.counts();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.malformed, 3u);
  EXPECT_EQ(c.foreign_version, 1u);
  EXPECT_EQ(c.foreign_finger, 1u);
  EXPECT_EQ(c.out_of_order, 2u);
  EXPECT_EQ(c.dropped(), 7u);
  EXPECT_EQ(rx.newest().seq, 10u);  // none of the refused ones replaced it
  EXPECT_EQ(rx.newest().x, 0.05f);
}

TEST(TipReceiver, ALostTipIsNewestButTheLastValidOneIsKept) {
  TipReceiver rx("127.0.0.1:0");
  Sender tx(rx.port());
  tx.tip(validTip(1, 0.04f));
  TipSample lost;
  lost.status = TipStatus::Lost, lost.seq = 2, lost.capture_time_us = 2000;
  tx.tip(lost);
  pollUntil(rx, 2);
  EXPECT_FALSE(rx.newest().valid());
  EXPECT_TRUE(std::isnan(rx.newest().x));  // the codec's NaN: no stale position to read
  ASSERT_TRUE(rx.hasValid());
  EXPECT_EQ(rx.newestValid().seq, 1u);
  EXPECT_EQ(rx.newestValid().x, 0.04f);
}

TEST(TipReceiver, SequenceWrapsAroundAsNewer) {
  TipReceiver rx("127.0.0.1:0");
  Sender tx(rx.port());
  tx.tip(validTip(0xFFFFFFFFu));
  tx.tip(validTip(0u));  // the next frame after the wrap
  // on a clock past both captures (frame 0xFFFFFFFF's is 71.6 min: on the host's own clock the
  // test would depend on how long the host has been up)
  pollUntil(rx, 2, static_cast<std::int64_t>(validTip(0xFFFFFFFFu).capture_time_us));
  EXPECT_EQ(rx.counts().accepted, 2u);
  EXPECT_EQ(rx.newest().seq, 0u);
}

TEST(TipReceiver, BadAddressesAndBusyPortsAreClearErrors) {
  EXPECT_THROW(TipReceiver("localhost:47000"), std::invalid_argument);  // numeric IPv4 only
  EXPECT_THROW(TipReceiver("127.0.0.1"), std::invalid_argument);
  EXPECT_THROW(TipReceiver("127.0.0.1:70000"), std::invalid_argument);
  EXPECT_THROW(TipReceiver("127.0.0.1:1", kTipFingers), std::invalid_argument);  // fingers 0..7
  EXPECT_THROW(TipReceiver("127.0.0.1:1", 6, 3), std::invalid_argument);
  EXPECT_THROW(TipReceiver("127.0.0.1:1", 0, 0), std::invalid_argument);
  TipReceiver first("127.0.0.1:0");
  try {
    TipReceiver second("127.0.0.1:" + std::to_string(first.port()));
    FAIL() << "bound a busy port";
  } catch (const TransportError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind"), std::string::npos);
  }
}

TEST(TipReceiver, ServesKFingersEachWithItsNewestValidTip) {
  TipReceiver rx("127.0.0.1:0", 1, 6);  // fingers 1..6 of a hand
  Sender tx(rx.port());
  std::uint64_t sent = 0;
  for (std::uint32_t seq = 1; seq <= 3; ++seq)
    for (std::uint8_t f = 0; f < kTipFingers; ++f, ++sent) {
      TipSample s = validTip(seq, 0.01f * f + 0.001f * seq, f);
      if (seq == 3 && f % 2 == 0) s = TipSample{}, s.finger = f, s.seq = seq;  // even fingers lost in frame 3
      tx.tip(s);
    }
  tx.tip(validTip(2, 0.5f, 4));  // finger 4's frame 2 again, late: not newer than its frame 3
  ++sent;
  pollUntil(rx, sent);
  EXPECT_EQ(rx.counts().foreign_finger, 6u);  // fingers 0 and 7, three frames each
  EXPECT_EQ(rx.counts().out_of_order, 1u);
  EXPECT_EQ(rx.counts().accepted, 18u);
  ASSERT_EQ(rx.fingers(), 6);
  for (int f = 1; f <= 6; ++f) {
    const int slot = f - 1;  // finger id 1 is slot 0
    ASSERT_TRUE(rx.hasSample(slot) && rx.hasValid(slot)) << f;
    EXPECT_EQ(rx.newest(slot).finger, f);
    EXPECT_EQ(rx.newest(slot).seq, 3u) << f;
    EXPECT_EQ(rx.newest(slot).valid(), f % 2 == 1) << f;
    const std::uint32_t valid_seq = f % 2 == 1 ? 3 : 2;
    EXPECT_EQ(rx.newestValid(slot).seq, valid_seq) << f;
    EXPECT_EQ(rx.newestValid(slot).x, 0.01f * f + 0.001f * valid_seq) << f;
  }
  EXPECT_EQ(rx.newest().finger, 1);  // a single finger's accessors: slot 0, its first finger
  EXPECT_FALSE(rx.serves(0));
  EXPECT_THROW(rx.newest(6), std::out_of_range);
  EXPECT_THROW(rx.newest(-1), std::out_of_range);
}
