// The grasp sequence's decisions (grasp_sequence.hpp), driven with made-up readings: each
// phase ends on what it is documented to end on, and on nothing else.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "softgrip/control/grasp_sequence.hpp"
#include "softgrip/control/sequenced_grasp_reference.hpp"
#include "softgrip/control/stiffness_error_fit.hpp"

using namespace softgrip;

namespace {

constexpr double kDt = 1e-3;

struct Driven {
  GraspSequence seq;
  double t = 0.0;
  explicit Driven(GraspSequenceSettings s, double width = 0.034) : seq(s) { seq.reset(0.0, width); }
  /// Periods until the phase changes or `limit` s pass; the readings from the callbacks.
  template <class Width, class Felt>
  double runUntilChange(double limit, Width width, Felt felt, double target) {
    const GraspPhase start = seq.phase();
    const double t0 = t;
    while (seq.phase() == start && t - t0 < limit) {
      t += kDt;
      seq.update(t, kDt, width(t), felt(t), target);
    }
    return t - t0;
  }
};

GraspSequenceSettings sequenceSettings() {
  GraspSequenceSettings s;
  s.enabled = true;
  s.hold_time = 2.0;
  return s;
}

}  // namespace

// Plausible bugs: contact read from the raw (unfiltered) squeeze, the width reference not
// closing at close_speed, the load ending before its ramp.
TEST(GraspSequence, ClosesAtItsSpeedUntilTheFeltSqueezeSaysContact) {
  Driven d(sequenceSettings());
  // the tips follow the reference exactly; the pads touch at 20 mm, then feel 0.1 N
  const double t_touch = (0.034 - 0.020) / 0.01;
  auto width = [&](double) { return std::max(0.020, d.seq.widthReference()); };
  auto felt = [&](double t) { return t >= t_touch ? 0.1 : 0.0; };
  d.runUntilChange(10.0, width, felt, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Load);
  // low-passed 0.1 N crosses 0.04 N after -tau ln(1 - 0.4) = 10.2 ms, but contact waits for
  // the width to stand (its twice low-passed rate falls from 10 to 5 mm/s after x tau with
  // (1 + x) e^-x = 1/2, x = 1.6783: 33.6 ms) and to lag its reference by 0.5 mm (50 ms), and
  // then for the cue to persist 2 tau (40 ms)
  const double x = 1.678347;
  ASSERT_NEAR((1 + x) * std::exp(-x), 0.5, 1e-6);
  EXPECT_NEAR(d.t, t_touch + std::max(x * 0.02, 0.25 * 0.002 / 0.01) + 2 * 0.02, 2e-3);
  EXPECT_NEAR(d.seq.widthReference(), 0.034 - 0.01 * d.t, 2e-5);
  EXPECT_FALSE(d.seq.positionsWidth());
  EXPECT_TRUE(d.seq.supportWanted());
  // the load ramps over load_time and ends only when the felt squeeze reaches 0.9 x target
  const double t_load = d.t;
  d.runUntilChange(10.0, width, [](double) { return 0.5; }, 1.0);  // 0.5 < 0.9: never
  EXPECT_EQ(d.seq.phase(), GraspPhase::Load);
  EXPECT_DOUBLE_EQ(d.seq.squeezeScale(), 1.0);
  d.runUntilChange(10.0, width, [](double) { return 0.95; }, 1.0);
  EXPECT_EQ(d.seq.phase(), GraspPhase::Hold);
  EXPECT_FALSE(d.seq.supportWanted());
  EXPECT_GT(d.t - t_load, 0.3);
}

// Plausible bugs: a stall measured from the wrong side, never ending the close.
TEST(GraspSequence, AStalledWidthIsContactToo) {
  Driven d(sequenceSettings());
  auto width = [&](double) { return std::max(0.025, d.seq.widthReference()); };  // stops at 25 mm
  d.runUntilChange(10.0, width, [](double) { return 0.0; }, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Load);
  EXPECT_NEAR(d.seq.widthReference(), 0.025 - 0.002 - 0.01 * 2 * 0.02, 1.1e-5);  // 2 mm behind, then 40 ms
}

// Plausible bugs: a contact cue that counts from the first period, where the width has not
// begun to follow its reference (it stands still and lags) and the felt squeeze jumps as the
// commands settle (the virtual rig's noise put 0.07 N there).
TEST(GraspSequence, NoContactBeforeTheReferenceHasClosedAStallGap) {
  Driven d(sequenceSettings());
  auto width = [](double) { return 0.034; };     // the tips stand where they started
  auto felt = [](double) { return 0.1; };        // and a squeeze is felt from the start
  d.runUntilChange(10.0, width, felt, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Load);
  // the felt cue needs the width 0.5 mm behind (50 ms) and still (at once: it never moved),
  // the felt filter at 0.04 N (10 ms): all before the reference has closed 2 mm (200 ms);
  // then the cue persists 40 ms
  EXPECT_NEAR(d.t, 0.002 / 0.01 + 2 * 0.02, 2e-3);
}

// The width the virtual rig's camera and angles give, as it read while seed 83's object
// stood between the pads (the plant's width still to 0.05 mm): it wanders from +0.9 mm to
// -0.9 mm in 72 ms and jumps back. Its twice low-passed rate swings to -20 mm/s and back, so
// the width's change says it stands still only now and then [m].
namespace {
double wander(double t) { return 0.9e-3 - 0.025 * std::fmod(t, 0.072); }
}  // namespace

// pressing() (the fit of the model's error takes no samples then) reads what the pads feel
// and the lag, not whether the width stands still. With the wandering width the contact was
// declared 0.72 s after the pads touched (seed 83's object on the virtual rig; here, 1.8 s).
// Plausible bugs: pressing tied to still(), to the contact's persistence, counted in free
// motion from the wandering lag, or before the reference is under way.
TEST(GraspSequence, TheTipsPushedAreSaidAtOnceThoughTheWidthWanders) {
  Driven d(sequenceSettings());
  const double t_touch = (0.034 - 0.020) / 0.01;
  auto width = [&](double t) { return std::max(0.020, d.seq.widthReference()) + wander(t); };
  // the pads press harder as the width loop pushes the reference on: 1 N/s (seed 83's run)
  auto felt = [&](double t) { return t >= t_touch ? 1.0 * (t - t_touch) : 0.0; };
  double first = -1.0, last_off = -1.0;
  while (d.seq.phase() == GraspPhase::Close && d.t < 10.0) {
    d.t += kDt;
    d.seq.update(d.t, kDt, width(d.t), felt(d.t), 1.0);
    if (d.seq.phase() != GraspPhase::Close) break;
    if (d.seq.pressing() && first < 0.0) first = d.t;
    if (!d.seq.pressing()) last_off = d.t;
  }
  ASSERT_GT(first, 0.0) << "never pressing";
  EXPECT_GT(first, t_touch) << "pressing in free motion";
  // the felt squeeze's 0.04 N rise comes some 60 ms after the touch (the ramp through the
  // 20 ms filter, less the slow average), the lag's 0.5 mm 50 ms after give or take 90 ms (the
  // wander): within the fit's 0.24 s hold-back, and it stays
  EXPECT_LT(first - t_touch, 0.15);
  EXPECT_LT(last_off, first + 0.1) << "the pressing came and went with the wander";
  EXPECT_FALSE(d.seq.pressing());  // not in the load
}

// still_from_angles: the width's rate given apart from the width (the tips' rates by the
// angles) decides whether it stands still; the width's wander then only moves the lag.
// Plausible bugs: the given rate ignored (the wandering width's change read: the contact
// comes 1.8 s after the touch), low-passed once instead of twice.
TEST(GraspSequence, AWidthRateGivenApartFromTheWanderingWidthSaysItStandsStill) {
  Driven d(sequenceSettings());
  const double t_touch = (0.034 - 0.020) / 0.01;
  while (d.seq.phase() == GraspPhase::Close && d.t < 10.0) {
    d.t += kDt;
    const double ref = d.seq.widthReference();
    const double rate = ref > 0.020 ? -0.01 : 0.0;  // the tips' true rate
    d.seq.update(d.t, kDt, std::max(0.020, ref) + wander(d.t), d.t >= t_touch ? 0.1 : 0.0, 1.0, rate);
  }
  ASSERT_EQ(d.seq.phase(), GraspPhase::Load);
  // the standing still comes 33.6 ms after the touch whatever the wander, then the cue
  // persists 40 ms; the lag's 0.5 mm comes within 140 ms (true lag 1.4 mm: above any wander)
  EXPECT_GT(d.t, t_touch + 0.0336 + 0.04 - 2e-3);
  EXPECT_LT(d.t, t_touch + 0.14 + 0.04 + 2e-3);
}

TEST(GraspSequence, NoPressingBeforeTheReferenceHasClosedAStallGap) {
  Driven d(sequenceSettings());
  auto width = [](double) { return 0.034; };  // the tips stand where they started
  auto felt = [](double) { return 0.1; };     // and a squeeze is felt from the start
  while (d.t < 0.002 / 0.01 - 2 * kDt) {
    d.t += kDt;
    d.seq.update(d.t, kDt, width(d.t), felt(d.t), 1.0);
    ASSERT_FALSE(d.seq.pressing()) << d.t;
  }
  d.runUntilChange(0.01, width, felt, 1.0);
  EXPECT_TRUE(d.seq.pressing());
}

// Plausible bugs: closing for ever on nothing, or squeezing on an empty hand.
TEST(GraspSequence, NothingBetweenTheTipsOpensThemAgain) {
  Driven d(sequenceSettings());
  auto width = [&](double) { return d.seq.widthReference(); };
  d.runUntilChange(10.0, width, [](double) { return 0.0; }, 1.0);
  EXPECT_EQ(d.seq.phase(), GraspPhase::Open);
  EXPECT_NEAR(d.t, (0.034 - 0.002) / 0.01, 2e-3);
  d.runUntilChange(10.0, width, [](double) { return 0.0; }, 1.0);
  EXPECT_EQ(d.seq.phase(), GraspPhase::Done);
  EXPECT_NEAR(d.seq.widthReference(), 0.002, 1e-12);  // back to where the tips were
}

// Plausible bugs: placing before hold_time, releasing without a ramp, opening to the wrong
// width, the support not wanted back before the squeeze is let go.
TEST(GraspSequence, HoldsForItsTimeThenPlacesReleasesAndOpens) {
  Driven d(sequenceSettings());
  bool opening = false;  // the tips stand at 34 mm (the object fills them) until they open
  auto width = [&](double) { return opening ? d.seq.widthReference() : 0.034; };
  auto squeeze = [](double) { return 1.0; };
  d.runUntilChange(10.0, width, squeeze, 1.0);  // contact at once (1 N felt)
  d.runUntilChange(10.0, width, squeeze, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Hold);
  EXPECT_NEAR(d.runUntilChange(10.0, width, squeeze, 1.0), 2.0, 1.5e-3);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Place);
  EXPECT_NEAR(d.runUntilChange(10.0, width, squeeze, 1.0), 1.0, 1.5e-3);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Release);
  EXPECT_TRUE(d.seq.supportWanted());
  d.t += kDt;
  d.seq.update(d.t, kDt, 0.034, 1.0, 1.0);
  EXPECT_NEAR(d.seq.squeezeScale(), 1.0 - kDt / 0.5, 1e-9);
  d.runUntilChange(10.0, width, squeeze, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Open);
  EXPECT_TRUE(d.seq.positionsWidth());
  opening = true;
  d.runUntilChange(10.0, width, squeeze, 1.0);
  EXPECT_EQ(d.seq.phase(), GraspPhase::Done);
  EXPECT_NEAR(d.seq.widthReference(), 0.034 + 2 * 0.005, 1e-12);
}

TEST(GraspSequence, BadSettingsAreRefusedNamingTheField) {
  GraspSequenceSettings s = sequenceSettings();
  s.close_speed = 0.0;
  try {
    GraspSequence seq(s);
    FAIL() << "close_speed = 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("close_speed"), std::string::npos) << e.what();
  }
  s = sequenceSettings();
  s.min_width = s.start_width;
  EXPECT_THROW(GraspSequence{s}, std::invalid_argument);
}

// Plausible bugs: the path's clock not starting at the lift, the placing move not ending at
// the path's start, derivatives that are not those of the positions.
TEST(SequencedGraspReference, RunsThePathFromTheLiftAndTakesItBackByMinimumJerk) {
  GraspSequenceSettings s = sequenceSettings();
  Driven d(s);
  auto width = [](double) { return 0.034; };
  auto squeeze = [](double) { return 1.0; };
  d.runUntilChange(10.0, width, squeeze, 1.0);
  d.runUntilChange(10.0, width, squeeze, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Hold);
  const auto path = thesisGraspReference();
  const SequencedGraspReference ref(path, d.seq);
  const double lift = d.seq.holdStart();
  for (double t : {lift, lift + 0.3, lift + 1.7})
    EXPECT_TRUE(ref.at(t).xL.isApprox(path->at(t - lift).xL, 1e-15)) << t;
  d.runUntilChange(10.0, width, squeeze, 1.0);
  ASSERT_EQ(d.seq.phase(), GraspPhase::Place);
  const double t0 = d.seq.placeStart(), T = s.place_time;
  EXPECT_TRUE(ref.at(t0).xL.isApprox(path->at(t0 - lift).xL, 1e-12));
  EXPECT_TRUE(ref.at(t0 + T).xL.isApprox(path->at(0.0).xL, 1e-12));
  EXPECT_TRUE(ref.at(t0 + T).dxL.isZero(1e-12));
  const double h = 1e-5;
  for (double u : {0.1, 0.45, 0.8}) {
    const double t = t0 + u * T;
    const Vec2 v = (ref.at(t + h).xL - ref.at(t - h).xL) / (2 * h);
    const Vec2 a = (ref.at(t + h).dxL - ref.at(t - h).dxL) / (2 * h);
    EXPECT_TRUE(ref.at(t).dxL.isApprox(v, 1e-6)) << u;
    EXPECT_TRUE(ref.at(t).ddxL.isApprox(a, 1e-5)) << u;
  }
}

// The stiffness error fit (stiffness_error_fit.hpp): the slope of a line through the origin,
// checked against the slope the samples were built with. Plausible bugs: the averages'
// factors swapped (e q over q), the first sample only, one segment's slope for both.
TEST(StiffnessErrorFit, ReadsEachSegmentsSlopeFromFreeMotion) {
  StiffnessErrorFit fit;
  const Vec2 dK(-0.0136, 0.007);  // told 20 % stiff on segment 1, 10 % soft on segment 2
  double t = 0.0;
  for (int k = 0; k < 2000; ++k, t += kDt) {
    // a slow closing bend, and a pressure reading's noise of 2e-4 N m (bounded, zero mean)
    const Vec2 q(0.4 + 0.1 * t, 1.6 - 0.2 * t);
    const Vec2 noise = 2e-4 * Vec2(std::sin(977.0 * t), std::cos(1311.0 * t));
    fit.add(kDt, 0.5, dK.cwiseProduct(q) + noise, q);
  }
  EXPECT_NEAR(fit.stiffnessError()[0], dK[0], 0.02 * std::abs(dK[0]));
  EXPECT_NEAR(fit.stiffnessError()[1], dK[1], 0.02 * std::abs(dK[1]));
  EXPECT_NEAR(fit.age(), 2.0, 1e-9);
  // a segment never bent has no slope to read
  StiffnessErrorFit flat;
  flat.add(kDt, 0.5, Vec2(1e-3, 1e-3), Vec2(0.0, 0.5));
  EXPECT_EQ(flat.stiffnessError()[0], 0.0);
  EXPECT_NEAR(flat.stiffnessError()[1], 1e-3 / 0.5, 1e-12);
}

// The slope used in contact leaves out the last held_back seconds: the pads press before the
// contact is declared. Plausible bugs: the newest snapshot read, snapshots never taken.
TEST(StiffnessErrorFit, TheHeldBackSlopeLeavesOutTheTouch) {
  StiffnessErrorFit fit;
  fit.reset(0.24);
  const Vec2 dK(-0.0136, -0.014), touch(0.05, 0.02);  // [N m/rad]; the pads' torque [N m]
  double t = 0.0;
  EXPECT_EQ(fit.stiffnessErrorHeldBack(), Vec2::Zero());  // nothing held back yet
  for (; t < 1.0 - 1e-9; t += kDt) {
    const Vec2 q(0.3 + 0.1 * t, 2.0 - 0.3 * t);
    fit.add(kDt, 0.5, dK.cwiseProduct(q), q);
  }
  for (; t < 1.12 - 1e-9; t += kDt) {  // 0.12 s of the pads pressing
    const Vec2 q(0.3 + 0.1 * t, 2.0 - 0.3 * t);
    fit.add(kDt, 0.5, dK.cwiseProduct(q) + touch, q);
  }
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(fit.stiffnessErrorHeldBack()[j], dK[j], 1e-9 * std::abs(dK[j])) << j;
    EXPECT_GT(std::abs(fit.stiffnessError()[j] - dK[j]), 0.05 * std::abs(dK[j])) << j;
  }
}
