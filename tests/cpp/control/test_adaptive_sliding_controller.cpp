#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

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
  opt.analysis = lyapunovAnalysis(c);  // only to check lyapunov() against the test's own V below
  return simulateClosedLoop<2>(rig, c, ref, duration, q0, opt);
}

AdaptiveSlidingGains wideLimits() {
  AdaptiveSlidingGains g;
  g.p_max = 50.0;  // the Lyapunov argument assumes the torque is applied unclipped
  return g;
}

double signal(const ClosedLoopLog& log, Eigen::Index k, const std::string& name) {
  const auto it = std::find(log.signal_names.begin(), log.signal_names.end(), name);
  if (it == log.signal_names.end()) throw std::runtime_error("no signal " + name);
  return log.signals(k, it - log.signal_names.begin());
}

// Eq. (4-11) written out here from the thesis, independently of the controller's lyapunov():
//   V = 1/2 s^T M s + 1/2 Dtheta^T Ld^-1 Dtheta + 1/2 D_q^T (Kp + Lambda Kv) D_q
//       + 1/2 DF^T P DF,
// s = D_dq + Lambda D_q (4-2), D_q = q - q_d, Dtheta = theta - theta_hat, DF = F - F_hat,
// P = 1 / force_gain. M is the true mass matrix (model layer), theta = [masses, K, D] of the
// truth, the estimates come from the controller's logged signals, the gains are the scalars
// of `g`. V_k pairs the state at sample k with the estimates the controller held then, i.e.
// after step k-1 (the initial estimate and F_hat = 0 for k = 0).
Eigen::VectorXd lyapunov411(const ClosedLoopLog& log, const FingerModel2& truth,
                            const FingerModel2& estimate, const AdaptiveSlidingGains& g) {
  const double Kv = g.Kv[0], Kp = g.Kp[0], Lambda = g.Lambda[0], Ld = g.Ld[0];
  const double P = 1.0 / g.force_gain[0];
  FingerData2 d(truth);
  Eigen::VectorXd V(log.t.size());
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    const Vec2 q = log.q.row(k).transpose(), dq = log.dq.row(k).transpose();
    const Vec2 eq = q - log.jointReference(0).row(k).transpose();
    const Vec2 s = dq - log.jointReference(1).row(k).transpose() + Lambda * eq;
    computeDynamics(truth, d, q, dq);
    double v = 0.5 * s.dot(d.M * s) + 0.5 * (Kp + Lambda * Kv) * eq.squaredNorm();
    for (int i = 0; i < 2; ++i) {
      const std::string seg = std::to_string(i + 1);
      const double m_hat = k == 0 ? estimate.mass[i] : signal(log, k - 1, "mass_hat_" + seg);
      const double K_hat = k == 0 ? estimate.stiffness[i] : signal(log, k - 1, "stiffness_hat_" + seg);
      const double D_hat = k == 0 ? estimate.damping[i] : signal(log, k - 1, "damping_hat_" + seg);
      v += 0.5 / Ld * (std::pow(truth.mass[i] - m_hat, 2) + std::pow(truth.stiffness[i] - K_hat, 2) +
                       std::pow(truth.damping[i] - D_hat, 2));
    }
    const Vec2 f_hat = k == 0 ? Vec2::Zero()
                              : Vec2(signal(log, k - 1, "fx_hat"), signal(log, k - 1, "fy_hat"));
    v += 0.5 * P * (log.tip_force.row(k).transpose() - f_hat).squaredNorm();
    V[k] = v;
  }
  return V;
}

Eigen::VectorXd trackingError(const ClosedLoopLog& log, int seg, double t0, double t1) {
  std::vector<double> e;
  for (Eigen::Index k = 0; k < log.t.size(); ++k)
    if (log.t[k] >= t0 && log.t[k] < t1) e.push_back(log.q(k, seg) - log.reference(k, seg));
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
  const Eigen::VectorXd V =
      lyapunov411(log, FingerModel2::thesis(), FingerModel2::thesis(), wideLimits());
  EXPECT_LT(largestRelativeIncrease(V), 1e-6);
  // The controller's analysis function lyapunov() computes the same V.
  for (Eigen::Index k = 0; k < V.size(); k += 500)
    EXPECT_NEAR(log.analysis[k], V[k], 1e-12 * V[0]) << "sample " << k;
}

// Initial estimates 30 % off: V (4-11) including the parameter error must not increase, and
// the tracking error shrinks as the estimates adapt.
TEST(AdaptiveSlidingController, LyapunovFunctionIsNonIncreasingWithWrongEstimates) {
  SinusoidReference2 ref(Vec2(0.8, 0.8), Vec2(0.4, 0.4), Vec2(2.0, 2.0), Vec2::Zero());
  const auto log = runIdeal(scaledEstimate(0.7), wideLimits(), ref, 20.0, Vec2(0.8, 0.8));
  const Eigen::VectorXd V =
      lyapunov411(log, FingerModel2::thesis(), scaledEstimate(0.7), wideLimits());
  EXPECT_LT(largestRelativeIncrease(V), 1e-6);
  EXPECT_LT(V[V.size() - 1], V[0]);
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
    const Eigen::VectorXd V =
        lyapunov411(log, FingerModel2::thesis(), scaledEstimate(1.3), wideLimits());
    const double increase = largestRelativeIncrease(V);
    EXPECT_LT(increase, 1e-4);
    if (rate == 1000.0) increase_1khz = increase;
    else EXPECT_LT(increase, 0.5 * increase_1khz);
    EXPECT_LT(V[V.size() - 1], V[0]);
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

// step() must not allocate (controller.hpp), for the fixed size and for Dynamic.
TEST(AdaptiveSlidingController, StepDoesNotAllocate) {
  AdaptiveSlidingController2 fixed(scaledEstimate(0.7));
  EXPECT_EQ(softgrip::test::allocationsInSteps<2>(fixed), 0);
  FingerModel estimate = FingerModel::thesis();
  estimate.mass *= 0.7;
  estimate.stiffness *= 0.7;
  estimate.damping *= 0.7;
  AdaptiveSlidingController dynamic(estimate);
  EXPECT_EQ(softgrip::test::allocationsInSteps<Dynamic>(dynamic), 0);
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
