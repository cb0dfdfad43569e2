// The slip detector (slip_detector.hpp) driven with made-up readings: it trips on the period
// the low-passed friction use reaches its share, not before and not unarmed, raises the target
// to its documented value, holds it, then relaxes it at its documented rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "softgrip/control/slip_detector.hpp"

using namespace softgrip;

namespace {

constexpr double kDt = 1e-3;

SlipDetectorSettings on() {
  SlipDetectorSettings s;
  s.enabled = true;
  return s;
}

GripForceSettings law() {
  GripForceSettings g;  // mu_min 0.5, margin 1.5, aim 1.2, force 0.05..2 N
  return g;
}

}  // namespace

// A load step from 0 to L with the squeeze N steady: the filtered load after n periods is
// L (1 - r^n), r = exp(-dt / filter_time), so the use |L_f| / (2 mu N) first reaches the share
// at n = ceil(ln(1 - share 2 mu N / L) / ln r), and it trips once it has stood there for
// dwell_time: on period n + dwell / dt - 1. Plausible bugs: the raw load read, the use's
// denominator the target instead of the felt squeeze, mu or the factor 2 dropped, no dwell.
TEST(SlipDetector, TripsOnThePeriodTheFilteredUseReachesItsShare) {
  for (double dwell : {0.0, 0.005}) {  // the default's and the virtual rig preset's
    SlipDetectorSettings s = on();
    s.dwell_time = dwell;
    const GripForceSettings g = law();
    SlipDetector d(s);
    d.reset();
    const double N = 0.4, L = 0.6;  // use -> 0.6 / (2 0.5 0.4) = 1.5
    // the squeeze's own filter starts at 0 too: hold it steady first
    for (int k = 0; k < 200; ++k) EXPECT_DOUBLE_EQ(d.update(kDt, Vec2::Zero(), N, 0.3, g, true), 0.3);
    EXPECT_FALSE(d.tripped());
    const double r = std::exp(-kDt / s.filter_time);
    const int n = int(std::ceil(std::log(1.0 - s.trip_share * 2.0 * g.friction_min * N / L) / std::log(r)));
    int tripped_at = -1;
    double out = 0.0;
    for (int k = 1; k <= 100 && tripped_at < 0; ++k) {
      out = d.update(kDt, Vec2(0.0, L), N, 0.3, g, true);
      if (d.tripped()) tripped_at = k;
    }
    const int at = n + std::max(0, int(std::lround(dwell / kDt)) - 1);
    EXPECT_EQ(tripped_at, at) << dwell;
    EXPECT_EQ(d.trips(), 1);
    const double Lf = L * (1.0 - std::pow(r, at));
    EXPECT_NEAR(out, s.boost * g.aim * g.margin * Lf / (2.0 * g.friction_min), 1e-12);
    EXPECT_GT(out, 0.3);
  }
}

// Plausible bugs: tripping while the object is on its support, or with the detector off.
TEST(SlipDetector, NeverTripsUnarmedOrOff) {
  const GripForceSettings g = law();
  for (bool enabled : {true, false}) {
    SlipDetectorSettings s = on();
    s.enabled = enabled;
    SlipDetector d(s);
    d.reset();
    for (int k = 0; k < 500; ++k) {
      const bool armed = !enabled;  // the enabled one unarmed, the disabled one armed
      EXPECT_DOUBLE_EQ(d.update(kDt, Vec2(0.0, 1.0), 0.1, 0.25, g, armed), 0.25);
    }
    EXPECT_EQ(d.trips(), 0);
    EXPECT_GT(d.use(), 1.0);  // it still reads the use
  }
}

// After the last trip the raised target holds for hold_time, then decays as exp(-t / relax)
// to below the law's target, which then rules; capped at force_max. Plausible bugs: no hold,
// relaxing at the filter's rate, the cap ignored.
TEST(SlipDetector, HoldsTheRaisedTargetThenRelaxesAtItsTimeConstantAndKeepsTheCap) {
  const SlipDetectorSettings s = on();
  GripForceSettings g = law();
  g.force_max = 0.8;
  SlipDetector d(s);
  d.reset();
  for (int k = 0; k < 200; ++k) d.update(kDt, Vec2::Zero(), 0.4, 0.1, g, true);
  for (int k = 0; k < 200; ++k) d.update(kDt, Vec2(0.0, 2.0), 0.4, 0.1, g, true);  // use 5: far past
  ASSERT_TRUE(d.tripped());
  EXPECT_DOUBLE_EQ(d.raised(), g.force_max);  // 1.5 x 1.8 x 2 N: capped
  // the load falls back (use 0.25): the trip ends once the filter has followed it; the raised
  // target then holds for hold_time after the last tripped period, then relaxes
  std::vector<double> out;
  int last = -1;
  for (int k = 0; k < 4000; ++k) {
    out.push_back(d.update(kDt, Vec2(0.0, 0.2), 0.4, 0.1, g, true));
    if (d.tripped()) last = k;
  }
  ASSERT_GE(last, 0);
  const int hold = int(std::round(s.hold_time / kDt)), relax = int(std::round(s.relax_time / kDt));
  EXPECT_DOUBLE_EQ(out[std::size_t(last + hold - 1)], g.force_max);
  EXPECT_NEAR(out[std::size_t(last + hold + relax)], g.force_max * std::exp(-1.0), 2e-3 * g.force_max);
  EXPECT_DOUBLE_EQ(out.back(), 0.1);  // the law's target again
  EXPECT_EQ(d.trips(), 1);
}

TEST(SlipDetector, BadSettingsAreRefusedNamingTheKey) {
  auto refused = [](SlipDetectorSettings s, const std::string& key) {
    try {
      SlipDetector d(s);
      ADD_FAILURE() << key << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("slip." + key), std::string::npos) << e.what();
    }
  };
  SlipDetectorSettings s = on();
  s.trip_share = 1.2;
  refused(s, "trip_share");
  s = on();
  s.filter_time = 0.0;
  refused(s, "filter_time");
  s = on();
  s.boost = 0.9;
  refused(s, "boost");
  s = on();
  s.dwell_time = -1e-3;
  refused(s, "dwell_time");
  s = on();
  s.relax_time = NAN;
  refused(s, "relax_time");
}
