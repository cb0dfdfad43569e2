// Fingertip (task-space) control: the kinematic pieces against independent computations, the
// adaptive Jacobian controller against its own theory on the ideal rig (error -> 0, V never
// increases), and no allocation in either Cartesian controller's step.
#include <gtest/gtest.h>

#include <random>

#include "softgrip/plant/virtual_rig.hpp"
#include "test_helpers.hpp"

namespace softgrip {
namespace {

using test::heapAllocationsDuring;

// The PCC tip written out from its formula (segment chord (L/q)(1 - cos q, sin q) turned by
// the angles before it): independent of kinematics.hxx.
Vec2 tipByFormula(const Vec2& q, const Vec2& L) {
  auto chord = [](double qi, double Li) {  // the series below 1e-3 rad (no cancellation)
    if (std::abs(qi) < 1e-3) return Vec2(Li * (qi / 2 - qi * qi * qi / 24), Li * (1 - qi * qi / 6));
    return Vec2(Li * (1.0 - std::cos(qi)) / qi, Li * std::sin(qi) / qi);
  };
  return chord(q[0], L[0]) + rotation(q[0]) * chord(q[1], L[1]);
}

TEST(TipKinematics, TipFromLengthsMatchesTheFormulaAndTheModel) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  FingerModel2 f = FingerModel2::thesis();
  FingerData2 d(f);
  for (int k = 0; k < 50; ++k) {
    const Vec2 q(u(rng), u(rng));
    const Vec2 L(0.05 + 0.02 * u(rng), 0.05 + 0.02 * u(rng));
    EXPECT_LT((tipFromLengths<2>(q, L) - tipByFormula(q, L)).norm(), 1e-12);
    f.length = L;
    computeKinematics(f, d, q);
    EXPECT_LT((tipFromLengths<2>(q, L) - d.tip).norm(), 1e-12);
  }
}

// d/dt tip(q(t), L) along q(t) = q + dq t, by central differences, against Y_J(q, dq) L, and
// against J(q, L) dq from the model's Jacobian.
TEST(TipKinematics, VelocityRegressorIsTheTimeDerivativeOfTheTip) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  FingerModel2 f = FingerModel2::thesis();
  FingerData2 d(f);
  for (int k = 0; k < 50; ++k) {
    const Vec2 q(u(rng), u(rng)), dq(u(rng), u(rng)), L(0.067, 0.077);
    const double h = 1e-6;
    const Vec2 fd = (tipByFormula(q + h * dq, L) - tipByFormula(q - h * dq, L)) / (2 * h);
    Mat2 YJ;
    velocityRegressor<2>(q, dq, YJ);
    EXPECT_LT((YJ * L - fd).norm(), 1e-8 * (1.0 + fd.norm()));
    computeKinematics(f, d, q);
    EXPECT_LT((YJ * L - d.J_tip * dq).norm(), 1e-12);
  }
  // At q = 0 too (the series branch of the PCC functions).
  Mat2 YJ;
  velocityRegressor<2>(Vec2::Zero(), Vec2(0.3, -0.2), YJ);
  const Vec2 L(0.067, 0.077), dq(0.3, -0.2);
  const Vec2 fd = (tipByFormula(1e-6 * dq, L) - tipByFormula(-1e-6 * dq, L)) / 2e-6;
  EXPECT_LT((YJ * L - fd).norm(), 1e-8);
}

TEST(DampedInverse, InvertsAwayFromTheSingularityAndStaysBoundedAtIt) {
  FingerModel2 f = FingerModel2::thesis();
  FingerData2 d(f);
  computeKinematics(f, d, Vec2(0.8, 0.9));
  const Vec2 v(0.01, -0.02);
  Vec2 dq;
  dampedInverseApply<2>(d.J_tip, 1e-7, v, dq);
  EXPECT_LT((d.J_tip * dq - v).norm(), 1e-9);
  // Both segments straight: J has rank 1; the damped inverse is bounded by |v| / (2 mu).
  computeKinematics(f, d, Vec2(Vec2::Zero()));
  EXPECT_LT(std::abs(d.J_tip.determinant()), 1e-12);
  const double mu = 0.005;
  dampedInverseApply<2>(d.J_tip, mu, v, dq);
  EXPECT_TRUE(dq.allFinite());
  EXPECT_LE((d.J_tip.transpose() * (d.J_tip * d.J_tip.transpose() + mu * mu * Mat2::Identity()).inverse()).norm(),
            1.0 / (2.0 * mu) + 1e-9);
}

// A camera 40 ms late: with exact lengths the estimator puts the tip where it is now, not
// where the camera saw it; an invalid sample is skipped (the last valid one carried on).
TEST(TipEstimator, CarriesALateCameraSampleToNow) {
  const Vec2 L(0.067, 0.077);
  TipEstimatorT<2> est(2);
  auto q_of = [](double t) { return Vec2(0.5 + 0.3 * std::sin(2 * t), 0.7 + 0.2 * std::cos(3 * t)); };
  MeasurementT<2> m = test::measurement(0.0, q_of(0.0));
  for (int k = 0; k <= 500; ++k) {
    const double t = k * 1e-3;
    m.t = t;
    m.q = q_of(t);
    if (k >= 40 && (k - 40) % 17 == 0) {  // a frame every 17 ms, 40 ms late
      m.tips[0].t = t - 0.040;
      m.tips[0].x = tipByFormula(q_of(t - 0.040), L);
      m.tips[0].valid = (k != 40 + 17 * 10);  // one lost frame
      m.tips[0].seq++;
    }
    const Vec2 x = est.update(m, L);
    if (k >= 40) {
      EXPECT_TRUE(est.hasCamera());
      EXPECT_LT((x - tipByFormula(q_of(t), L)).norm(), 1e-9) << "k = " << k;
    } else {
      EXPECT_FALSE(est.hasCamera());  // the kinematics alone until the first frame
      EXPECT_LT((x - tipByFormula(q_of(t), L)).norm(), 1e-12);
    }
  }
  // Wrong lengths: the camera still fixes the position, the kinematics only the motion since.
  TipEstimatorT<2> est2(2);
  m = test::measurement(0.0, q_of(0.0));
  double worst_camera = 0.0;
  for (int k = 0; k <= 300; ++k) {
    const double t = k * 1e-3;
    m.t = t;
    m.q = q_of(t);
    if (k % 17 == 0) {
      m.tips[0] = {t - 0.025, tipByFormula(q_of(t - 0.025), L), true, std::uint32_t(k)};
    }
    const Vec2 x = est2.update(m, 0.7 * L);
    if (k > 50) worst_camera = std::max(worst_camera, (x - tipByFormula(q_of(t), L)).norm());
  }
  const double kinematics_alone = (tipByFormula(q_of(0.3), 0.7 * L) - tipByFormula(q_of(0.3), L)).norm();
  EXPECT_LT(worst_camera, 0.1 * kinematics_alone);
}

// With a residual time constant tau the camera only supplies the model's error, low-passed
// over the frames; the motion comes from the angles at once. The camera sees the true tip
// plus an offset d (the lengths' error, say) that steps from d1 to d2 at 0.3 s. Frames come
// every 17 ms, so after the step the residual is, in closed form,
// d2 + (d1 - d2) exp(-(t_c - t_last) / tau), t_last the capture time of the last frame before.
TEST(TipEstimator, AResidualTimeFollowsTheModelsErrorAtItsRateAndTheMotionAtOnce) {
  const Vec2 L(0.067, 0.077), d1(0.002, -0.001), d2(-0.001, 0.003);
  const double tau = 0.1, t_step = 0.3;
  TipEstimatorT<2> est(2);
  est.setResidualTime(tau);
  auto q_of = [](double t) { return Vec2(0.5 + 0.3 * std::sin(2 * t), 0.7 + 0.2 * std::cos(3 * t)); };
  MeasurementT<2> m = test::measurement(0.0, q_of(0.0));
  double t_last = -1.0, t_cam = -1.0;
  int checked = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    m.t = t;
    m.q = q_of(t);
    if (k >= 25 && (k - 25) % 17 == 0) {  // 25 ms late
      t_cam = t - 0.025;
      if (t_cam < t_step) t_last = t_cam;
      m.tips[0] = {t_cam, Vec2(tipByFormula(q_of(t_cam), L) + (t_cam < t_step ? d1 : d2)), true, std::uint32_t(k)};
    }
    const Vec2 x = est.update(m, L);
    if (t_cam < 0.0) continue;
    const Vec2 r = t_cam < t_step ? d1 : Vec2(d2 + (d1 - d2) * std::exp(-(t_cam - t_last) / tau));
    ASSERT_LT((x - (tipByFormula(q_of(t), L) + r)).norm(), 1e-12) << "t = " << t;
    ++checked;
  }
  EXPECT_GT(checked, 900);
}

// On white camera noise of sigma per frame, a first-order low-pass with a = 1 - exp(-h/tau)
// leaves a variance of a / (2 - a) sigma^2 per axis. Checked over 20 000 frames at rest, as a
// z-score against the sample variance's standard error for the AR(1) process it is
// (2 s^4 (1 + rho^2) / ((1 - rho^2) N), rho = 1 - a).
TEST(TipEstimator, AResidualTimeAveragesTheCameraNoiseAsAFirstOrderLowPass) {
  const Vec2 L(0.067, 0.077), q(0.6, 0.8);
  const double tau = 0.2, h = 1.0 / 60.0, sigma = 2e-4;
  TipEstimatorT<2> est(2);
  est.setResidualTime(tau);
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, sigma);
  MeasurementT<2> m = test::measurement(0.0, q);
  const Vec2 truth = tipByFormula(q, L);
  const int frames = 20000, warmup = 200;
  double sum2 = 0.0;
  for (int k = 0; k < frames + warmup; ++k) {
    m.t = (k + 1) * h;
    m.tips[0] = {k * h, Vec2(truth + Vec2(noise(gen), noise(gen))), true, std::uint32_t(k)};
    const Vec2 e = est.update(m, L) - truth;
    if (k >= warmup) sum2 += e.squaredNorm();
  }
  const double var = sum2 / (2.0 * frames);  // per axis, mean known (0)
  const double a = 1.0 - std::exp(-h / tau), rho = 1.0 - a;
  const double expected = a / (2.0 - a) * sigma * sigma;
  const double se = std::sqrt(2.0 * (1 + rho * rho) / ((1 - rho * rho) * 2.0 * frames)) * expected;
  EXPECT_LT(std::abs(var - expected) / se, 3.0) << "variance " << var << " expected " << expected;
  EXPECT_LT(var, 0.05 * sigma * sigma);  // tau = 12 frames: under a twentieth of the raw noise
}

// A reachable ellipse: 5 mm around the tip at q = (0.9, 1.1), where the thesis finger is
// far from its singularity and the path keeps every angle above 0.4 rad (checked below), so
// no chamber has to vent to follow it.
std::shared_ptr<TipCurveReference> reachableEllipse(const FingerModel2& f) {
  const Vec2 c = tipFromLengths<2>(Vec2(0.9, 1.1), f.length);
  return ellipseTipReference(c, Vec2(0.005, 0.005), Vec2(1.0, 1.0), Vec2(0.0, M_PI / 2));
}

struct LyapunovRun {
  double e_first = 0, e_last = 0, worst_rise = 0, v0 = 0, v_end = 0, q_min = 1e9;
  Vec2 f_hat_end = Vec2::Zero(), d_hat_end = Vec2::Zero(), q_end = Vec2::Zero();
};

// The ideal rig gives exact dq and an exact, current tip; mu is tiny so that
// J_hat J_hat^+ = I, as the analysis assumes; p_max is out of reach (no saturation).
LyapunovRun runOnIdealRig(double dynamics_factor, const Vec2& tip_force = Vec2::Zero(), double force_gain = 0.0,
                          bool adapt_model = true, double torque_gain = 0.0,
                          std::shared_ptr<TipCurveReference> path = nullptr) {
  const FingerModel2 truth = FingerModel2::thesis();
  IdealRigConfig rc;
  rc.integrator = Method::Ros2;
  rc.substeps = 4;
  rc.p_max = 10.0;
  rc.tip_force = tip_force;
  IdealRig2 rig(truth, rc);
  CartesianAdaptiveGains g;
  g.load_observer = false;  // the gradient length law of eq. 5-17, whose V this is
  g.singularity_damping = 1e-7;
  g.p_max = 10.0;
  g.Ld = Eigen::VectorXd::Constant(1, 0.01);
  g.Lk = Eigen::VectorXd::Constant(1, 0.02);
  g.La = Eigen::VectorXd::Constant(1, 1e-4);
  g.force_gain = Eigen::VectorXd::Constant(1, force_gain);
  g.torque_gain = Eigen::VectorXd::Constant(1, torque_gain);
  if (!adapt_model) g.Ld = g.Lk = g.La = Eigen::VectorXd::Zero(1);
  CartesianAdaptiveController2 c(test::scaledEstimate(dynamics_factor), g);
  const auto ref = path ? path : reachableEllipse(truth);
  TipClosedLoopOptionsT<2> opt;
  opt.analysis = [&c](const FingerModel2& tr, const Vec2& q, const Vec2& dq, const TipReference& r, const Vec2& f) {
    return c.lyapunov(tr, q, dq, r, f);
  };
  const ClosedLoopLog log = simulateClosedLoop<2>(rig, c, *ref, 20.0, Vec2(0.9, 1.1), opt);
  EXPECT_EQ(log.measurement_names.size(), 5u);
  LyapunovRun out;
  for (Eigen::Index k = 0; k < log.t.size(); ++k) {
    const double e = (log.tip.row(k) - log.reference.row(k).head<2>()).norm();
    if (log.t[k] < 1.0) out.e_first = std::max(out.e_first, e);
    if (log.t[k] > 15.0) out.e_last = std::max(out.e_last, e);
    if (k > 0) out.worst_rise = std::max(out.worst_rise, log.analysis[k] - log.analysis[k - 1]);
    out.q_min = std::min(out.q_min, log.q.row(k).minCoeff());
  }
  out.v0 = log.analysis[0];
  out.v_end = log.analysis[log.t.size() - 1];
  out.f_hat_end = c.forceHat();
  out.d_hat_end = c.torqueHat();
  out.q_end = log.q.row(log.t.size() - 1).transpose();
  return out;
}

// Must show (issue): exact kinematics, no force, no noise: the tracking error goes to 0 and
// V never increases (every law on: lengths, dynamics and alpha may move; V accounts for it).
TEST(CartesianAdaptive, ErrorVanishesAndLyapunovNeverIncreasesWithTheExactModel) {
  const LyapunovRun r = runOnIdealRig(1.0);
  EXPECT_GT(r.q_min, 0.4);       // the path stays in the unidirectional finger's reach
  EXPECT_GT(r.e_first, 4e-3);    // it starts 5 mm off
  EXPECT_LT(r.e_last, 0.01 * r.e_first);
  EXPECT_LT(r.worst_rise, 1e-6 * r.v0);  // rounding and the 1 kHz discretisation only
}

// The same with masses, K and D 30 % low: V still never increases (beyond the
// discretisation of a 1 kHz law) while the estimates adapt, and it falls by most of V(0).
TEST(CartesianAdaptive, LyapunovNeverIncreasesWhileTheDynamicsAdapt) {
  const LyapunovRun r = runOnIdealRig(0.7);
  EXPECT_GT(r.q_min, 0.4);
  EXPECT_LT(r.worst_rise, 1e-3 * r.v0);
  EXPECT_LT(r.v_end, 0.25 * r.v0);
}

// A constant tip force the law is not told of, with its force estimate (f_hat' = P^-1 J_hat s).
// Every law on: the V that counts the force error never increases beyond the 1 kHz
// discretisation (measured 3.6e-6 V(0)). The model exact and held, only the force adapting:
// f_hat converges to the force and the tip error vanishes; without the estimate the same
// force leaves an offset (the mutant the estimate is for).
TEST(CartesianAdaptive, AConstantTipForceIsEstimatedAndLyapunovNeverIncreases) {
  const Vec2 f(0.08, -0.05);
  const LyapunovRun all = runOnIdealRig(1.0, f, 3.0);
  EXPECT_GT(all.q_min, 0.4);
  EXPECT_LT(all.worst_rise, 1e-5 * all.v0);
  const LyapunovRun force_only = runOnIdealRig(1.0, f, 3.0, false);
  EXPECT_LT(force_only.worst_rise, 1e-5 * force_only.v0);
  EXPECT_LT((force_only.f_hat_end - f).norm(), 0.02 * f.norm()) << force_only.f_hat_end.transpose();
  EXPECT_LT(force_only.e_last, 1e-4);
  const LyapunovRun blind = runOnIdealRig(1.0, f, 0.0, false);
  EXPECT_GT(blind.e_last, 1e-3);
}

// The joint torque bias (d_hat' = -Gamma s, tau += d_hat): with the dynamics 30 % off and every
// law on, V with its term 1/2 |d_hat|^2 / Gamma (the truth has no bias) never increases beyond
// the 1 kHz discretisation (one rise of 7e-4 V(0) in the first period, as without the bias). Held at a point under a constant tip force, the model exact and
// held and no force estimate, d_hat ends as the torque that force exerts, -J(q)^T f with J the
// truth's Jacobian at the final angles (the model's kinematics, not the controller's), and the
// tip is on the point; with Gamma = 0 the same force leaves an offset.
TEST(CartesianAdaptive, TheTorqueBiasKeepsLyapunovAndCancelsAConstantTorque) {
  const LyapunovRun all = runOnIdealRig(0.7, Vec2::Zero(), 0.0, true, 0.05);
  EXPECT_GT(all.q_min, 0.4);
  EXPECT_LT(all.worst_rise, 1e-3 * all.v0);
  // It falls, but not by most of V(0) as without the bias (0.18 V(0)): the bias takes the
  // model's residual at a pose at once, and what is left to teach the parameters is smaller
  // (measured 0.84 V(0) at 20 s).
  EXPECT_LT(all.v_end, 0.9 * all.v0);

  const FingerModel2 truth = FingerModel2::thesis();
  const Vec2 point = tipFromLengths<2>(Vec2(0.9, 1.1), truth.length);
  const auto hold = ellipseTipReference(point, Vec2::Zero(), Vec2(1.0, 1.0), Vec2::Zero());
  const Vec2 f(0.05, -0.03);
  const LyapunovRun biased = runOnIdealRig(1.0, f, 0.0, false, 0.05, hold);
  FingerData2 d(truth);
  computeKinematics(truth, d, biased.q_end);
  const Vec2 expected = -d.J_tip.transpose() * f;
  EXPECT_LT((biased.d_hat_end - expected).norm(), 0.02 * expected.norm())
      << biased.d_hat_end.transpose() << " vs " << expected.transpose();
  EXPECT_LT(biased.e_last, 1e-4);
  const LyapunovRun blind = runOnIdealRig(1.0, f, 0.0, false, 0.0, hold);
  EXPECT_GT(blind.e_last, 1e-3);
}

// The valve lead (valve_lag T_v, pressure_loop_time T_d): the laws learn from the wanted
// pressure p and the valve gets p through (1 + T_v s) / (1 + T_d s)^2, so that a first-order
// valve of lag T_v applies p / (1 + T_d s)^2. Two controllers, with and without the lead, fed
// the same measurements want the same pressures (nothing the lead does feeds back into the
// laws); the commands of each are put through a first-order valve here (exact for a command
// held over the period), and the lead's chamber is compared with the wanted pressure put
// through two first-order lags of T_d (exact, also computed here). Without the lead the
// chamber lags by T_v = 30 / 50 ms (the mutant: lead off, or T_v given to the wrong chamber).
TEST(CartesianAdaptive, TheValveLeadMakesALaggingValveApplyTheWantedPressureAfter2Td) {
  const FingerModel2 f = FingerModel2::thesis();
  const Vec2 tv(0.03, 0.05);
  const double td = 0.005, dt = 1e-3;
  CartesianAdaptiveGains g;
  g.p_max = 10.0;  // no clipping at the top
  CartesianAdaptiveController2 plain(test::scaledEstimate(0.7), g);
  g.valve_lag = tv;
  g.pressure_loop_time = td;
  CartesianAdaptiveController2 lead(test::scaledEstimate(0.7), g);
  MeasurementT<2> m;
  m.q = Vec2(0.9, 1.1);
  m.p = Vec2::Zero();
  m.dq = Vec2::Zero();
  TipReference r;
  r.x = tipFromLengths<2>(Vec2(0.9, 1.1), f.length);
  plain.reset(m);
  lead.reset(m);
  Vec2 valve_lead, valve_plain, z1, z2;  // chambers behind each command; p / (1 + T_d s)^2
  double err_lead = 0.0, err_plain = 0.0, p_range = 0.0, p_low = 1e9;
  for (int k = 0; k < 3000; ++k) {
    m.t = k * dt;
    for (int i = 0; i < 2; ++i) {
      m.q[i] = (i ? 1.1 : 0.9) + 0.05 * std::sin(2.0 * M_PI * (1.0 + i) * m.t);
      m.dq[i] = 0.05 * 2.0 * M_PI * (1.0 + i) * std::cos(2.0 * M_PI * (1.0 + i) * m.t);
    }
    if (k % 17 == 0) m.tips[0] = {m.t - 0.025, tipFromLengths<2>(m.q, f.length), true, std::uint32_t(k)};
    const Vec2 p = plain.step(dt, m, r);
    const Vec2 u = lead.step(dt, m, r);
    if (k == 0) valve_lead = valve_plain = z1 = z2 = p;
    if (m.t >= 0.5) {  // the start transients gone (5 T_v)
      err_lead = std::max(err_lead, (valve_lead - z2).cwiseAbs().maxCoeff());
      err_plain = std::max(err_plain, (valve_plain - z2).cwiseAbs().maxCoeff());
      p_range = std::max(p_range, p.maxCoeff());
      p_low = std::min(p_low, p.minCoeff());
    }
    for (int i = 0; i < 2; ++i) {  // the command held over the next period
      const double av = -std::expm1(-dt / tv[i]), ad = -std::expm1(-dt / td);
      valve_lead[i] += av * (u[i] - valve_lead[i]);
      valve_plain[i] += av * (p[i] - valve_plain[i]);
      z2[i] += ad * (z1[i] - z2[i]);
      z1[i] += ad * (p[i] - z1[i]);
    }
  }
  EXPECT_GT(p_low, 0.0);  // never clipped at 0: the lead's model holds throughout
  EXPECT_GT(p_range - p_low, 0.2);  // the wanted pressure moves (measured 0.65-0.92 bar)
  // the lead's Euler step of p_f (dt / (2 T_d) of a step: measured 2.9e-4 bar) against the
  // chamber behind the plain command (measured 8.7e-3 bar)
  EXPECT_LT(err_lead, 5e-4);
  EXPECT_GT(err_plain, 5e-3);
}

TEST(CartesianControllers, RefuseARigWithoutATipSource) {
  VirtualRigConfig cfg;  // camera off
  VirtualRig2 rig(FingerModel2::thesis(), cfg);
  CartesianAdaptiveController2 c(FingerModel2::thesis());
  const auto ref = reachableEllipse(FingerModel2::thesis());
  try {
    simulateClosedLoop<2>(rig, c, *ref, 1.0, Vec2(0.7, 0.7));
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing: tip"), std::string::npos) << e.what();
  }
}

TEST(CartesianControllers, StepsDoNotAllocateAndFaultOnNaN) {
  const FingerModel2 f = FingerModel2::thesis();
  CartesianAdaptiveController2 a(f);
  CartesianFlController2 fl(f);
  CartesianAdaptiveController ad(FingerModel(f.length, f.mass, f.stiffness, f.damping, f.alpha));
  CartesianAdaptiveGains lead_gains;  // the valve lead on
  lead_gains.valve_lag = Vec2(0.03, 0.05);
  CartesianAdaptiveController ad_lead(FingerModel(f.length, f.mass, f.stiffness, f.damping, f.alpha), lead_gains);
  auto steps = [](auto& c, auto q0) {
    using V = decltype(q0);
    MeasurementT<V::RowsAtCompileTime> m;
    const int n = c.n();
    m.q = V::Constant(n, 0.6);
    m.p = V::Zero(n);
    m.dq = V::Zero(n);
    TipReference r;
    r.x = Vec2(0.08, 0.09);
    c.reset(m);
    bool faulted = false;
    const long allocs = heapAllocationsDuring([&] {
      for (int k = 0; k < 300; ++k) {
        m.t = k * 1e-3;
        for (int i = 0; i < n; ++i) m.q[i] = 0.6 + 0.3 * std::sin(0.01 * k + i);
        if (k % 17 == 0) m.tips[0] = {m.t - 0.025, Vec2(0.08, 0.1), k != 34, std::uint32_t(k)};
        if (k == 200) m.q[0] = std::numeric_limits<double>::quiet_NaN();
        const auto& p = c.step(1e-3, m, r);
        if (k == 200) faulted = c.fault() == ControllerFault::NonFiniteMeasurement && p.isZero();
      }
    });
    EXPECT_TRUE(faulted);
    return allocs;
  };
  EXPECT_EQ(steps(a, Vec2()), 0);
  EXPECT_EQ(steps(fl, Vec2()), 0);
  EXPECT_EQ(steps(ad, Eigen::VectorXd(2)), 0);
  EXPECT_EQ(steps(ad_lead, Eigen::VectorXd(2)), 0);
}

}  // namespace
}  // namespace softgrip
