// Tip stream datagrams: random bytes of random sizes are never accepted. In the fuzz
// executable so that scripts/run_tests.sh also runs it under AddressSanitizer (the decoder
// must never read past the n bytes it was given).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "softgrip/io/tip_datagram.hpp"

using namespace softgrip::io;
using Bytes = std::vector<std::uint8_t>;

TEST(TipDatagramFuzz, RandomBytesAreNeverAccepted) {
  // 2 x 10^5 random datagrams of the right size and random sizes: a CRC-32 passes one in
  // 2^32 by chance, so none may be accepted, and the decoder never reads past n.
  std::mt19937_64 rng(1414);
  TipSample d;
  int accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::size_t n = (i % 2) ? kTipDatagramSize : static_cast<std::size_t>(rng() % 80);
    Bytes b(n);
    for (auto& c : b) c = static_cast<std::uint8_t>(rng());
    int version = -1;
    accepted += decodeTipDatagram(b.data(), b.size(), d, version) == TipReject::None;
  }
  EXPECT_EQ(accepted, 0);
}
