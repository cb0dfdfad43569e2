#include <gtest/gtest.h>

#include <random>

#include "allocation_counter.hpp"
#include "test_helpers.hpp"

using namespace softgrip;
using softgrip::test::measurement;
using softgrip::test::reference;
using softgrip::test::rms;
using softgrip::test::scaledEstimate;

namespace {

ClosedLoopLog runIdeal(const FingerModel2& estimate, const AdaptiveSlidingGains& gains,
                       const ReferenceGenerator2& ref, double duration, const Vec2& q0,
                       const IdealRigConfig& cfg = IdealRigConfig()) {
  IdealRig2 rig(FingerModel2::thesis(), cfg);
  AdaptiveSlidingController2 c(estimate, gains);
  ClosedLoopOptions opt;
  opt.log_lyapunov = true;
  return simulateClosedLoop<2>(rig, c, ref, duration, q0, opt);
}

AdaptiveSlidingGains wideLimits() {
  AdaptiveSlidingGains g;
  g.p_max = 50.0;  // the Lyapunov argument assumes the torque is applied unclipped
  return g;
}

Eigen::VectorXd trackingError(const ClosedLoopLog& log, int seg, double t0, double t1) {
  std::vector<double> e;
  for (Eigen::Index k = 0; k < log.t.size(); ++k)
    if (log.t[k] >= t0 && log.t[k] < t1) e.push_back(log.q(k, seg) - log.q_ref(k, seg));
  return Eigen::Map<Eigen::VectorXd>(e.data(), Eigen::Index(e.size()));
}

// Largest increase of V between consecutive samples, relative to V(0).
double largestRelativeIncrease(const Eigen::VectorXd& v) {
  double worst = 0.0;
  for (Eigen::Index k = 1; k < v.size(); ++k) worst = std::max(worst, (v[k] - v[k - 1]) / v[0]);
  return worst;
}

}  // namespace

// Eq. 4-7 on the reference trajectory with exact parameters: no error terms are active, so
// the torque is the model's inverse dynamics along q_d (computed here by the model layer).
TEST(AdaptiveSlidingController, TorqueOnTheReferenceIsTheInverseDynamics) {
  const FingerModel2 truth = FingerModel2::thesis();
  AdaptiveSlidingController2 c(truth);
  const Vec2 q(0.7, 0.9), dq(0.3, -0.4), ddq(-1.0, 2.0);
  c.reset(measurement(0.0, q, &dq));
  c.step(1e-3, measurement(0.0, q, &dq), reference(q, dq, ddq));
  FingerData2 d(truth);
  const Vec2 tau = inverseDynamics(truth, d, q, dq, ddq);
  EXPECT_NEAR(c.torque()[0], tau[0], 1e-14);
  EXPECT_NEAR(c.torque()[1], tau[1], 1e-14);
  EXPECT_EQ(c.slidingVariable(), Vec2::Zero());
}

// With exact initial parameters (and F = F_hat = 0) the error decays to zero; the sampled
// controller (torque held over each period) only leaves a residual of order dt.
TEST(AdaptiveSlidingController, ExactModelTracksWithErrorGoingToZero) {
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
  const auto log = runIdeal(FingerModel2::thesis(), wideLimits(), ref, 10.0, Vec2(0.5, 0.5));
  for (int i = 0; i < 2; ++i) {
    const double early = trackingError(log, i, 0.0, 0.5).cwiseAbs().maxCoeff();
    const double late = trackingError(log, i, 9.0, 10.0).cwiseAbs().maxCoeff();
    EXPECT_GT(early, 0.2);
    EXPECT_LT(late, 0.01 * early) << "segment " << i + 1;  // still falling (F_hat relaxes slowly)
  }
  EXPECT_LT(largestRelativeIncrease(log.lyapunov), 1e-6);
}

// Initial estimates 30 % off: V (4-11) including the parameter error must not increase, and
// the tracking error shrinks as the estimates adapt.
TEST(AdaptiveSlidingController, LyapunovFunctionIsNonIncreasingWithWrongEstimates) {
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
  const auto log = runIdeal(scaledEstimate(0.7), wideLimits(), ref, 20.0, Vec2(0.8, 0.8));
  EXPECT_LT(largestRelativeIncrease(log.lyapunov), 1e-6);
  EXPECT_LT(log.lyapunov[log.lyapunov.size() - 1], log.lyapunov[0]);
  for (int i = 0; i < 2; ++i)
    EXPECT_LT(rms(trackingError(log, i, 15.0, 20.0)), 0.5 * rms(trackingError(log, i, 0.0, 5.0)))
        << "segment " << i + 1;
}

// A constant tip force (a steady push on the tip) enters V through DF = F - F_hat. The
// sampled loop adds increases of order dt (they shrink with the sample period).
TEST(AdaptiveSlidingController, LyapunovFunctionIsNonIncreasingUnderAConstantTipForce) {
  SinusoidReference2 ref(Vec2(0.7, 0.7), Vec2(0.3, 0.3), Vec2(2.0, 2.0), Vec2::Zero());
  double increase_1khz = 0.0;
  for (double rate : {1000.0, 4000.0}) {
    IdealRigConfig cfg;
    cfg.tip_force = Vec2(-0.2, 0.05);
    cfg.sample_rate = rate;
    const auto log = runIdeal(scaledEstimate(1.3), wideLimits(), ref, 10.0, Vec2(0.7, 0.7), cfg);
    const double increase = largestRelativeIncrease(log.lyapunov);
    EXPECT_LT(increase, 1e-4);
    if (rate == 1000.0) increase_1khz = increase;
    else EXPECT_LT(increase, 0.5 * increase_1khz);
    EXPECT_LT(log.lyapunov[log.lyapunov.size() - 1], log.lyapunov[0]);
    const int fx = int(std::find(log.signal_names.begin(), log.signal_names.end(), "fx_hat") -
                       log.signal_names.begin());
    EXPECT_LT(log.signals(log.t.size() - 1, fx), -0.05);  // F_hat moved towards F
  }
}

// References that ask for more than p_max or for negative pressure: commands stay in
// [0, p_max], estimates stay in their box, and tracking recovers once the reference is
// reachable again (no wound-up estimate).
TEST(AdaptiveSlidingController, StaysStableWhenTheReferenceIsUnreachable) {
  for (double unreachable : {3.0, -0.6}) {
    SmoothStepReference2 ref(Vec2::Constant(unreachable), Vec2(0.6, 0.6), 6.0, 1.0);
    AdaptiveSlidingGains g;  // p_max = 2 bar
    const auto log = runIdeal(scaledEstimate(0.7), g, ref, 14.0, Vec2(0.3, 0.3));
    EXPECT_TRUE(log.p_cmd.allFinite());
    EXPECT_GE(log.p_cmd.minCoeff(), 0.0);
    EXPECT_LE(log.p_cmd.maxCoeff(), 2.0);
    EXPECT_TRUE(log.signals.allFinite());
    for (int i = 0; i < 2; ++i) {
      const double mid = trackingError(log, i, 8.0, 10.0).cwiseAbs().maxCoeff();
      const double late = trackingError(log, i, 12.0, 14.0).cwiseAbs().maxCoeff();
      EXPECT_LT(late, 0.1) << "unreachable " << unreachable << ", segment " << i + 1;
      EXPECT_LT(late, mid) << "unreachable " << unreachable << ", segment " << i + 1;
    }
  }
}

TEST(AdaptiveSlidingController, EstimatesStayInTheirBoxUnderHeavyNoise) {
  AdaptiveSlidingGains g;
  g.Ld = Eigen::VectorXd::Constant(1, 10.0);  // absurdly fast adaptation
  g.force_gain = Eigen::VectorXd::Constant(1, 1e4);
  AdaptiveSlidingController2 c(scaledEstimate(0.7), g);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
  c.reset(measurement(0.0, Vec2(0.8, 0.8)));
  const ThetaVec<2> upper = 5.0 * dynamicParameters(scaledEstimate(0.7));
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 1e-3;
    const Vec2 q = ref.at(t).q + Vec2(noise(rng), noise(rng));
    const Vec2 p = c.step(1e-3, measurement(t, q), ref.at(t));
    ASSERT_TRUE(p.allFinite());
    ASSERT_GE(c.thetaHat().minCoeff(), 0.0);
    ASSERT_TRUE((c.thetaHat().array() <= upper.array() + 1e-15).all());
    ASSERT_LE(c.forceHat().cwiseAbs().maxCoeff(), 2.0);
  }
}

TEST(AdaptiveSlidingController, NonFiniteMeasurementCommandsZeroAndReportsTheFault) {
  AdaptiveSlidingController2 c(scaledEstimate(0.7));
  const Vec2 q(0.5, 0.5);
  c.reset(measurement(0.0, q));
  c.step(1e-3, measurement(0.0, q), reference(Vec2(0.8, 0.8)));
  const ThetaVec<2> theta = c.thetaHat();
  MeasurementT<2> bad = measurement(1e-3, q);
  bad.p[1] = std::numeric_limits<double>::infinity();
  const Vec2 p = c.step(1e-3, bad, reference(Vec2(0.8, 0.8)));
  EXPECT_EQ(p, Vec2::Zero());
  EXPECT_EQ(c.fault(), ControllerFault::NonFiniteMeasurement);
  EXPECT_EQ(c.thetaHat(), theta);
  EXPECT_EQ(c.step(std::nan(""), measurement(2e-3, q), reference(Vec2(0.8, 0.8))), Vec2::Zero());
  EXPECT_EQ(c.fault(), ControllerFault::InvalidTimeStep);
  c.step(1e-3, measurement(3e-3, q), reference(Vec2(0.8, 0.8)));
  EXPECT_EQ(c.fault(), ControllerFault::Ok);
  EXPECT_TRUE(c.signals().values().allFinite());
}

TEST(AdaptiveSlidingController, StepDoesNotAllocate) {
  AdaptiveSlidingController2 c(scaledEstimate(0.7));
  c.reset(measurement(0.0, Vec2(0.1, 0.1)));
  const std::size_t before = softgrip::test::allocationCount();
  for (int k = 0; k < 100; ++k)
    c.step(1e-3, measurement(k * 1e-3, Vec2(0.1, 0.2)), reference(Vec2(0.8, 0.8)));
  EXPECT_EQ(softgrip::test::allocationCount(), before);
}

TEST(AdaptiveSlidingController, PublishesNamedSignals) {
  AdaptiveSlidingController2 c(FingerModel2::thesis());
  EXPECT_EQ(c.signals().index("s_1"), 0);
  EXPECT_GE(c.signals().index("mass_hat_2"), 0);
  EXPECT_GE(c.signals().index("V_hat"), 0);
  EXPECT_EQ(c.signals().size(), int(c.signals().names().size()));
}

// The rig's supervisor limits every command's slope (20 bar/s). Before the controller knew
// that limit, its adaptation laws integrated torque the supervisor never let through: from
// rest, 0.8 rad below the reference, F_hat reached ~0.1 N in the first 50 ms, a spurious tip
// force (free motion) that took ~20 s to decay. With the limit the command ramps at 20 bar/s
// and theta_hat and F_hat hold while it binds; without it the same steps move both.
TEST(AdaptiveSlidingController, AdaptationHoldsWhileTheRateLimitHoldsTheCommand) {
  AdaptiveSlidingGains limited;
  limited.rate_limit = 20.0;  // bar/s
  AdaptiveSlidingController2 with(scaledEstimate(0.7), limited), without(scaledEstimate(0.7));
  const Vec2 q = Vec2::Zero();
  with.reset(measurement(0.0, q));
  without.reset(measurement(0.0, q));
  const ThetaVec<2> theta0 = with.thetaHat();
  Vec2 last = Vec2::Zero();
  for (int k = 0; k < 10; ++k) {  // 10 ms: 0.2 bar, below the ~0.4 bar both segments ask
    const double t = 1e-3 * k;
    const Vec2 p = with.step(1e-3, measurement(t, q), reference(Vec2(0.8, 0.8)));
    EXPECT_LE((p - last).cwiseAbs().maxCoeff(), 20.0 * 1e-3 + 1e-12);
    EXPECT_GT(p.minCoeff(), last.minCoeff());  // ramping up, never jumping
    last = p;
    const Vec2 p_free = without.step(1e-3, measurement(t, q), reference(Vec2(0.8, 0.8)));
    EXPECT_LT(p.maxCoeff() - p_free.minCoeff(), 0.0);  // really held back
  }
  EXPECT_EQ(with.forceHat(), Vec2::Zero());
  EXPECT_EQ(with.thetaHat(), theta0);
  EXPECT_GT(without.forceHat().norm(), 1e-3);
  EXPECT_GT((without.thetaHat() - theta0).norm(), 0.0);
}
