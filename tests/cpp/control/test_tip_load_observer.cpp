// The camera's load observer (control/tip_load_observer.hpp): its measurement model against
// the virtual rig's own deflection balance, the Kalman filter's energy balance (the Lyapunov
// function z~^T P^-1 z~ falls by exactly the normalised innovation at each update when the
// model is linear and noise-free), and a load step going to the force, not the lengths.
#include <gtest/gtest.h>

#include <random>

#include "softgrip/control/tip_load_observer.hpp"
#include "softgrip/plant/virtual_rig.hpp"

namespace softgrip {
namespace {

TEST(TipLoadObserver, DeflectedTipIsTheVirtualRigsAtRest) {
  const FingerModel2 f = FingerModel2::thesis();
  for (const Vec2 force : {Vec2(0.2, 0.0), Vec2(-0.15, 0.1), Vec2(0.05, -0.2)}) {
    VirtualRigConfig cfg;
    cfg.base_compliance = 2.0;
    cfg.junction_compliance = 3.0;
    cfg.force.enabled = true;
    cfg.force.start = 0.0;
    cfg.force.force = force;
    VirtualRig2 rig(f, cfg);
    rig.setCommand(Vec2(1.0, 1.2));
    for (int k = 0; k < 4000; ++k) rig.advance();
    const Vec2 q = rig.q();
    Mat2N<2> Y(2, 2);
    kinematicRegressorInto<2>(q, Y);
    Vec2 beta = Vec2::Zero();
    const Vec2 w = deflectTip(Y * f.length, Y.col(0) * f.length[0], Vec2(2.0, 3.0), force, beta);
    EXPECT_LT((w - rig.tip()).norm(), 1e-9) << force.transpose();
    EXPECT_NEAR(beta[0], rig.baseDeflection(), 1e-9);
    EXPECT_NEAR(beta[1], rig.junctionDeflection(), 1e-9);
    EXPECT_GT((w - Y * f.length).norm(), 1e-3);  // the load does bend it, by millimetres
  }
}

TEST(TipLoadObserver, LyapunovFallsByTheNormalisedInnovation) {
  // No compliance: x = Y_k(q) L is linear in L and H = [Y_k, 0] exact; no process noise, a
  // noise-free camera. Then V = DL^T P_LL^-1 DL obeys V+ = V - nu^T S^-1 nu at every update.
  TipLoadObserverSettings s;
  s.length_walk = 0.0;
  s.force_walk = 0.0;
  s.force_jump = 0.0;
  s.jump_gate = 1e300;  // every sample used
  TipLoadObserverT<2> obs(2, s);
  const Vec2 L(0.067, 0.077), L0 = 0.7 * L;
  obs.reset(L0, 0.5 * L0, 2.0 * L0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.2, 1.6);
  auto lyapunov = [&] {
    const Vec2 dl = L - obs.lengths();
    return double(dl.transpose() * obs.covariance().topLeftCorner<2, 2>().inverse() * dl);
  };
  double v = lyapunov();
  for (int k = 0; k < 60; ++k) {
    const Vec2 q(u(rng), u(rng));
    obs.update(q, tipFromLengths<2>(q, L), k / 60.0);
    const double v1 = lyapunov();
    EXPECT_NEAR(v1, v - obs.nis(), 1e-6 * (v + 1e-12)) << "update " << k;
    EXPECT_LE(v1, v + 1e-12);
    v = v1;
  }
  EXPECT_LT((obs.lengths() - L).norm(), 1e-6);  // a prior of 30 % against 60 samples of 0.2 mm
  EXPECT_EQ(obs.force(), Vec2::Zero());
}

TEST(TipLoadObserver, ALoadStepGoesToTheForceNotTheLengths) {
  TipLoadObserverSettings s;
  s.compliance = Vec2(2.0, 3.0);
  TipLoadObserverT<2> obs(2, s);
  const Vec2 L(0.067, 0.077), L0 = 0.7 * L;
  obs.reset(L0, 0.5 * L0, 2.0 * L0);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, s.camera_noise);
  const Vec2 load(0.2, 0.0);
  double worst_length_after = 0.0, force_err_sum = 0.0, force_err_max = 0.0;
  int late = 0;
  for (int k = 0; k < 60 * 15; ++k) {  // 60 Hz, 15 s, the load from 5 to 15 s
    const double t = k / 60.0;
    const Vec2 q(0.9 + 0.3 * std::sin(t), 1.1 + 0.3 * std::cos(0.7 * t));
    const Vec2 f = t >= 5.0 ? load : Vec2::Zero();
    Mat2N<2> Y(2, 2);
    kinematicRegressorInto<2>(q, Y);
    Vec2 beta = Vec2::Zero();
    const Vec2 w = deflectTip(Y * L, Y.col(0) * L[0], s.compliance, f, beta);
    obs.update(q, w + Vec2(noise(rng), noise(rng)), t);
    if (t > 4.0 && t < 5.0) EXPECT_LT((obs.lengths().array() / L.array() - 1.0).abs().maxCoeff(), 0.01);
    if (t >= 5.0) worst_length_after = std::max(worst_length_after, (obs.lengths().array() / L.array() - 1.0).abs().maxCoeff());
    if (t >= 5.2) {
      const double err = (obs.force() - load).norm();
      force_err_sum += err;
      force_err_max = std::max(force_err_max, err);
      ++late;
    }
  }
  EXPECT_LT(worst_length_after, 0.01);   // the lengths stay within 1 % through the step
  // From 0.2 s after the step the force is within 10 mN on average (the camera's 0.2 mm is
  // ~10 mN of load through this pose's compliance) and never 0.1 N off.
  EXPECT_LT(force_err_sum / late, 0.01);
  EXPECT_LT(force_err_max, 0.1);
  EXPECT_GE(obs.jumps(), 1);
}

TEST(TipLoadObserver, RefusesABadSettingByName) {
  TipLoadObserverSettings s;
  s.camera_noise = 0.0;
  EXPECT_THROW({ TipLoadObserverT<2> o(2, s); }, std::invalid_argument);
  s = TipLoadObserverSettings();
  s.compliance[1] = -1.0;
  try {
    TipLoadObserverT<2> o(2, s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("compliance (junction)"), std::string::npos);
  }
}

}  // namespace
}  // namespace softgrip
