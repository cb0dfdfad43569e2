// The single-purpose safety helpers, each alone: clamp, rate limiter, watchdog, low-pass
// filter, plus the SPSC ring and the timing histogram the loop relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "softgrip/rt/lowpass_filter.hpp"
#include "softgrip/rt/pressure_clamp.hpp"
#include "softgrip/rt/rate_limiter.hpp"
#include "softgrip/rt/spsc_ring.hpp"
#include "softgrip/rt/timing_stats.hpp"
#include "softgrip/rt/watchdog.hpp"

using namespace softgrip;
using namespace softgrip::rt;

TEST(PressureClamp, OutputLiesInZeroToPmaxAndNonFiniteVents) {
  PressureClampT<2> clamp(Vec2(1.5, 2.0));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  for (int i = 0; i < 1000; ++i) {
    const Vec2 p(u(rng), u(rng));
    const Vec2 c = clamp(p);
    EXPECT_GE(c[0], 0.0);
    EXPECT_LE(c[0], 1.5);
    EXPECT_GE(c[1], 0.0);
    EXPECT_LE(c[1], 2.0);
    if (p[0] >= 0 && p[0] <= 1.5) EXPECT_EQ(c[0], p[0]);  // identity inside the range
  }
  const Vec2 c = clamp(Vec2(NAN, INFINITY));
  EXPECT_EQ(c[0], 0.0);
  EXPECT_EQ(c[1], 0.0);  // +inf is not a command: vent, do not saturate to p_max
}

TEST(RateLimiter, StepNeverExceedsRateTimesDtAndReachesTheTarget) {
  RateLimiterT<2> lim(Vec2(10.0, 5.0), Vec2::Zero());
  const double dt = 1e-3;
  Vec2 prev = Vec2::Zero();
  for (int k = 0; k < 1000; ++k) {
    const Vec2 out = lim(Vec2(2.0, -1.0), dt);
    EXPECT_LE(std::abs(out[0] - prev[0]), 10.0 * dt + 1e-12);
    EXPECT_LE(std::abs(out[1] - prev[1]), 5.0 * dt + 1e-12);
    prev = out;
  }
  EXPECT_DOUBLE_EQ(prev[0], 2.0);  // 2 bar at 10 bar/s takes 200 ms < 1 s
  EXPECT_DOUBLE_EQ(prev[1], -1.0);
}

TEST(Watchdog, ExpiresExactlyAfterTheTimeoutSinceTheLastFeed) {
  Watchdog w(20'000'000);
  EXPECT_FALSE(w.expired(1'000'000'000));  // not armed
  w.arm(0);
  EXPECT_FALSE(w.expired(20'000'000));
  EXPECT_TRUE(w.expired(20'000'001));
  w.feed(15'000'000);
  EXPECT_FALSE(w.expired(35'000'000));
  EXPECT_TRUE(w.expired(35'000'001));
}

TEST(LowPassFilter, StepResponseFollowsTheContinuousFirstOrderLag) {
  const double fc = 30.0, dt = 1e-3;
  LowPassFilterT<2> f(fc, dt);
  f(Vec2::Zero());
  Vec2 y;
  for (int k = 1; k <= 50; ++k) {
    y = f(Vec2(1.0, 2.0));
    const double exact = 1.0 - std::exp(-2 * M_PI * fc * k * dt);  // ZOH-exact for a step
    ASSERT_NEAR(y[0], exact, 1e-12);
    ASSERT_NEAR(y[1], 2 * exact, 1e-12);
  }
}

TEST(SpscRing, DeliversEveryItemInOrderAcrossThreads) {
  SpscRing<std::uint64_t> ring(1024);
  constexpr std::uint64_t kN = 1'000'000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kN;)
      if (ring.push(i)) ++i;
  });
  std::uint64_t expect = 0, v;
  while (expect < kN)
    if (ring.pop(v)) ASSERT_EQ(v, expect++);
  producer.join();
  EXPECT_FALSE(ring.pop(v));
}

TEST(SpscRing, RefusesPushWhenFull) {
  SpscRing<int> ring(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));
  int v;
  EXPECT_TRUE(ring.pop(v));
  EXPECT_EQ(v, 0);
  EXPECT_TRUE(ring.push(4));
}

TEST(TimingStats, QuantilesMatchASortedSampleToOneMicrosecond) {
  TimingStats s;
  std::vector<std::int64_t> v;
  std::mt19937 rng(5);
  std::exponential_distribution<double> e(1.0 / 20000.0);
  for (int i = 0; i < 10000; ++i) {
    const auto x = static_cast<std::int64_t>(e(rng));
    v.push_back(x);
    s.addLatency(x);
  }
  std::sort(v.begin(), v.end());
  for (double q : {0.5, 0.9, 0.99}) {
    const std::int64_t exact = v[static_cast<std::size_t>(q * (v.size() - 1))];
    EXPECT_NEAR(static_cast<double>(s.quantileNs(q)), static_cast<double>(exact), 1000.0);
  }
  EXPECT_EQ(s.maxNs(), v.back());
}

#include "softgrip/rt/supervisor.hpp"

namespace io = softgrip::io;

static io::SegmentCalibration supervisedSegment(double p_max) {
  io::SegmentCalibration s;
  s.flex = {0, 0, 0.001, -0.5, 2.5};
  s.pressure = {0, 0, 0.001, -0.2, 2.2};
  s.valve = {0, 0, 1000, 4095};
  s.p_max_bar = p_max;
  return s;
}

TEST(Supervisor, CommandIsClampedThenRateLimited) {
  const io::SegmentCalibration seg[2] = {supervisedSegment(1.5), supervisedSegment(2.0)};
  rt::Supervisor sup(seg, 10.0);
  const double dt = 1e-3;
  Vec2 u = Vec2::Zero();
  for (int k = 0; k < 400; ++k) {
    const Vec2 next = sup.command(Vec2(5.0, -1.0), dt);
    EXPECT_LE(std::abs(next[0] - u[0]), 10.0 * dt + 1e-12);  // never faster than 10 bar/s
    u = next;
  }
  EXPECT_DOUBLE_EQ(u[0], 1.5);  // saturated at p_max of segment 1
  EXPECT_DOUBLE_EQ(u[1], 0.0);  // never below 0
  EXPECT_GT(sup.clampedCount(), 0);
}

TEST(Supervisor, ReadingOutsideItsRangeOrNonFiniteIsRefusedWithItsName) {
  const io::SegmentCalibration seg[2] = {supervisedSegment(1.5), supervisedSegment(2.0)};
  rt::Supervisor sup(seg, 10.0);
  char why[256];
  EXPECT_TRUE(sup.readingOk(Vec2(0.5, 0.5), Vec2(1.0, 1.0), why, sizeof why));
  EXPECT_FALSE(sup.readingOk(Vec2(0.5, 3.0), Vec2(1.0, 1.0), why, sizeof why));
  EXPECT_STREQ(why, "segment 2 flex reading 3 rad outside [-0.5, 2.5]");
  EXPECT_FALSE(sup.readingOk(Vec2(0.5, 0.5), Vec2(NAN, 1.0), why, sizeof why));
  EXPECT_NE(std::string(why).find("segment 1 pressure reading nan"), std::string::npos) << why;
}
