// GripperRig: the composition (bit-identical fingers without the object), the grasp's
// statics against each finger's own equilibrium (eq. 3-19 with the contact force), mirror
// symmetry, a drop in free fall, the staggered scheme against a 16x finer run, config errors,
// and no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "../heap_allocations.hpp"
#include "softgrip/plant/gripper_rig.hpp"

using namespace softgrip;

namespace {

VirtualRigConfig quiet() {
  VirtualRigConfig c;
  c.flex_noise = c.flex_quantum = c.pressure_noise = 0.0;
  return c;
}

// A grasp made: both fingers at p0 (thesis chapter 7's height, ~82 mm), each settled alone
// against a fixed wall where the 20 mm square's side face will be (the default 200 mm base
// separation, the contact's stiffness and damping): the fingers start in their contact
// equilibrium, only the object's weight is not yet carried.
struct Grasp {
  Vec<2> p0, q;
  Vec2 tip;  // finger base frame
  GripperRigConfig cfg;
  Vec<4> q0() const { return (Vec<4>() << q, q).finished(); }
  Vec<4> p() const { return (Vec<4>() << p0, p0).finished(); }
  Vec3 pose() const { return Vec3(0.0, tip.y(), 0.0); }
};

Grasp grasp(const Vec<2>& p0 = Vec<2>(1.0, 1.5), double side = 0.02) {
  Grasp g;
  g.p0 = p0;
  g.cfg.finger = {quiet(), quiet()};
  g.cfg.object.side = side;
  VirtualRigConfig wall = quiet();
  wall.obstacle.enabled = true;
  wall.obstacle.point = Vec2(0.5 * g.cfg.frame.base_separation - 0.5 * g.cfg.object.side, 0.0);
  wall.obstacle.normal = Vec2(-1.0, 0.0);
  wall.obstacle.stiffness = g.cfg.contact.stiffness;
  wall.obstacle.damping = g.cfg.contact.damping;
  VirtualRig2 lone(FingerModel2::thesis(), wall);
  lone.reset(Vec<2>::Zero(), p0);
  for (int k = 0; k < 3000; ++k) lone.advance();
  g.q = lone.q();
  g.tip = lone.tip();
  return g;
}

// Moves the held object up and down by ~9 mm (segment 2 of both fingers, in phase). Only the
// symmetric motion: the grasp's tilt mode is unstable (docs/virtual_rig.md), so open-loop
// commands that differ between the fingers roll the object out within a few tenths of a s.
Vec<4> sineCommand(const Grasp& g, int k) {
  const double t = k * 1e-3, s = std::sin(3.0 * t);
  return (Vec<4>() << g.p0[0] + 0.1 * s, g.p0[1] + 0.3 * s, g.p0[0] + 0.1 * s, g.p0[1] + 0.3 * s).finished();
}

}  // namespace

// Plausible bugs: the refactored sub-step path differing from advance(), the fingers'
// noise streams or seeds crossed, the camera's tip not mirrored into the gripper frame.
TEST(GripperRig, WithoutObjectEachFingerIsExactlyALoneRig) {
  GripperRigConfig cfg;
  cfg.object_enabled = false;
  cfg.finger[0].seed = 11;
  cfg.finger[0].camera.enabled = true;
  cfg.finger[0].camera.drop_probability = 0.1;
  cfg.finger[1].seed = 12;
  cfg.finger[1].obstacle.enabled = true;
  cfg.finger[1].force.enabled = true;
  cfg.finger[1].force.start = 0.2;
  cfg.finger[1].base_compliance = 1.0;
  cfg.finger[1].camera.enabled = true;
  FingerModel2 f2 = FingerModel2::thesis();
  f2.stiffness *= 1.2;
  GripperRig g(FingerModel2::thesis(), f2, cfg);
  VirtualRig2 a(FingerModel2::thesis(), cfg.finger[0]), b(f2, cfg.finger[1]);
  const Vec<4> q0(0.1, 0.2, 0.3, 0.0);
  g.reset(q0);
  a.reset(q0.head<2>());
  b.reset(q0.tail<2>());
  EXPECT_EQ(g.provides(), unsigned(kSignalAngles | kSignalPressures | kSignalTip));
  int valid_frames = 0;
  for (int k = 0; k < 600; ++k) {
    const Vec<4> p(1.0 + std::sin(0.01 * k), 0.6, 0.8, 1.2 + std::cos(0.013 * k));
    g.setCommand(p);
    a.setCommand(p.head<2>());
    b.setCommand(p.tail<2>());
    g.advance();
    a.advance();
    b.advance();
    const MeasurementT<4>& m = g.measurement();
    ASSERT_EQ(m.t, a.measurement().t);
    for (int j = 0; j < 2; ++j) {
      ASSERT_EQ(m.q[j], a.measurement().q[j]) << k;
      ASSERT_EQ(m.q[2 + j], b.measurement().q[j]) << k;
      ASSERT_EQ(m.p[j], a.measurement().p[j]) << k;
      ASSERT_EQ(m.p[2 + j], b.measurement().p[j]) << k;
      ASSERT_EQ(g.q()[2 + j], b.q()[j]) << k;
      ASSERT_EQ(g.dq()[j], a.dq()[j]) << k;
    }
    ASSERT_EQ(m.tips[0].seq, a.measurement().tips[0].seq);
    ASSERT_EQ(m.tips[0].valid, a.measurement().tips[0].valid);
    if (m.tips[0].valid) {
      ++valid_frames;
      ASSERT_EQ(m.tips[0].x.x(), 0.1 - a.measurement().tips[0].x.x());  // finger 1 mirrored, at +100 mm
      ASSERT_EQ(m.tips[0].x.y(), a.measurement().tips[0].x.y());
    }
    if (m.tips[1].valid) ASSERT_EQ(m.tips[1].x.x(), -0.1 + b.measurement().tips[0].x.x());
  }
  EXPECT_GT(valid_frames, 20);
  EXPECT_EQ(g.tip(1).x(), -0.1 + b.tip().x());
  EXPECT_FALSE(g.dropped());
}

// Held at rest, each finger is in the static balance of eq. (3-19) with the contact force:
// G(q) + K q = alpha p + J^T f, f the contact's force on its tip mirrored into the finger's
// frame. Plausible bugs: the mirror applied twice or not at all, action and reaction not
// opposite, the force missing from one ROS2 stage.
TEST(GripperRig, HeldGraspIsInEachFingersStaticBalance) {
  const Grasp gr = grasp();
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  g.reset(gr.q0(), gr.pose(), gr.p());
  g.setCommand(gr.p());
  for (int k = 0; k < 3000; ++k) g.advance();
  ASSERT_FALSE(g.dropped());
  const FingerModel2 m = FingerModel2::thesis();
  FingerData2 data(m);
  const GraspedObjectConfig obj;
  Vec2 on_object = obj.mass * obj.gravity;
  for (int i = 0; i < 2; ++i) {
    const ContactState c = g.contact(i);
    ASSERT_TRUE(c.in_contact) << i;
    EXPECT_FALSE(c.sliding);
    const Vec2 tangent(-c.normal.y(), c.normal.x());
    const Vec2 on_tip = c.normal_force * c.normal + c.tangential_force * tangent;
    on_object -= on_tip;
    const Vec<2> q = g.q().segment<2>(2 * i);
    computeKinematics(m, data, q);
    const Vec<2> lhs = inverseDynamics(m, data, q, Vec<2>::Zero().eval(), Vec<2>::Zero().eval());
    const Vec<2> rhs = m.alpha.cwiseProduct(g.chamberPressure().segment<2>(2 * i)) +
                       data.J_tip.transpose() * GripperFrame::vectorToGripper(i, on_tip);
    EXPECT_NEAR((lhs - rhs).norm(), 0.0, 1e-7) << "finger " << i + 1;
    EXPECT_GT(c.normal_force, 0.5 * obj.mass * 9.81 / g.config().contact.friction);
  }
  EXPECT_NEAR(on_object.norm(), 0.0, 1e-7);  // the object at rest: contacts carry its weight
  // Identical fingers and commands: the grasp is mirror-symmetric about x = 0.
  EXPECT_NEAR(g.objectPose()[0], 0.0, 1e-12);
  EXPECT_NEAR(g.objectPose()[2], 0.0, 1e-9);
  EXPECT_NEAR(g.tip(0).x(), -g.tip(1).x(), 1e-12);
}

// An immovable (1e9 kg), frictionless object with the fingers pressing its side faces is, for
// each finger, the lone rig's obstacle wall with the same penalty law: the same trajectory
// through the moving contact. Plausible bugs: the field's force or velocity not mirrored,
// the contact's damping or W matrix in the wrong frame, a lag between finger and object.
TEST(GripperRig, ImmovableFrictionlessObjectIsEachFingersObstacleWall) {
  Grasp gr = grasp(Vec<2>(1.0, 1.5), 0.06);  // 60 mm: the tip stays on the face (a wall has no corner)
  gr.cfg.object.mass = 1e9;
  gr.cfg.object.gravity = Vec2::Zero();
  gr.cfg.contact.friction = 0.0;
  gr.cfg.contact.tangential_stiffness = 1e-12;  // > 0 by validation; W then equals the wall's
  gr.cfg.contact.tangential_damping = 0.0;
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  VirtualRigConfig wall = quiet();
  wall.obstacle.enabled = true;
  wall.obstacle.point = Vec2(0.5 * gr.cfg.frame.base_separation - 0.5 * gr.cfg.object.side, 0.0);
  wall.obstacle.stiffness = gr.cfg.contact.stiffness;
  wall.obstacle.damping = gr.cfg.contact.damping;
  wall.substeps = g.substeps();
  VirtualRig2 lone(FingerModel2::thesis(), wall);
  g.reset(gr.q0(), gr.pose(), gr.p());
  lone.reset(gr.q, gr.p0);
  double worst = 0.0;
  int touching = 0;
  for (int k = 0; k < 1000; ++k) {
    const double s = std::sin(5.0 * k * 1e-3);
    const Vec<2> p(gr.p0[0] + 0.6 * s, gr.p0[1] + 1.0 * s);  // slides along the face, leaves it
    g.setCommand((Vec<4>() << p, p).finished());
    lone.setCommand(p);
    g.advance();
    lone.advance();
    worst = std::max(worst, (g.q().head<2>() - lone.q()).cwiseAbs().maxCoeff());
    worst = std::max(worst, (g.q().tail<2>() - lone.q()).cwiseAbs().maxCoeff());
    touching += g.contact(0).in_contact ? 1 : 0;
  }
  std::printf("immovable object vs wall: %.3g rad, in contact %d of 1000 samples\n", worst, touching);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(touching, 100);
  EXPECT_LT(touching, 1000);
}

// The held grasp is a saddle of the potential energy, written here from the laws alone:
// fingers 1/2 q^T K q + gravity - alpha p . q (constant pressure torques), the contact springs
// 1/2 k_n d^2 and 1/2 k_t s^2 with the anchors pinned on the side faces where the equilibrium's
// tangential forces put them, and the object's weight. Its gradient vanishes at the simulated
// equilibrium, and its Hessian has exactly one negative eigenvalue whose mode is the object's
// tilt with the fingers moving antisymmetrically: the open-loop tilt instability the plant
// shows (docs/virtual_rig.md) follows from the energy, not from the integrator. Plausible bugs:
// an equilibrium that is not one (a force missing from the simulation), a tilt instability
// that is only a coding error (then the Hessian would be positive definite).
TEST(GripperRig, HeldGraspIsASaddleOfThePotentialAlongTheTilt) {
  const Grasp gr = grasp();
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  g.reset(gr.q0(), gr.pose(), gr.p());
  g.setCommand(gr.p());
  for (int k = 0; k < 3000; ++k) g.advance();
  ASSERT_FALSE(g.dropped());
  const FingerModel2 m = FingerModel2::thesis();
  const GripperRigConfig& c = g.config();
  const double half = 0.5 * c.object.side, kn = c.contact.stiffness, kt = c.contact.tangential_stiffness;
  auto rot = [](double a) { return (Mat2() << std::cos(a), -std::sin(a), std::sin(a), std::cos(a)).finished(); };
  const Vec3 pose = g.objectPose();
  double anchor_y[2];  // on face x = +-a/2 (object frame), from f_t = -k_t s, s = n_x (p_y - anchor_y)
  for (int i = 0; i < 2; ++i) {
    const ContactState st = g.contact(i);
    const Vec2 b = rot(pose[2]).transpose() * (st.point - pose.head<2>());
    const double nx = i == 0 ? 1.0 : -1.0;
    anchor_y[i] = b.y() + st.tangential_force / kt / nx;
  }
  using X = Eigen::Matrix<double, 7, 1>;  // q (4), object x, y, angle
  FingerData2 data(m);
  auto potential = [&](const X& x) {
    double v = -c.object.mass * c.object.gravity.dot(x.segment<2>(4));
    const Mat2 R = rot(x[6]);
    for (int i = 0; i < 2; ++i) {
      const Vec<2> q = x.segment<2>(2 * i);
      const Energy e = energy(m, data, q, Vec<2>::Zero().eval());
      v += e.gravity + e.elastic - m.alpha.dot(gr.p0.cwiseProduct(q));
      computeKinematics(m, data, q);
      const Vec2 pl = R.transpose() * (c.frame.pointToGripper(i, data.tip) - x.segment<2>(4));
      const double nx = i == 0 ? 1.0 : -1.0, d = half - nx * pl.x(), s = nx * (pl.y() - anchor_y[i]);
      v += (d > 0.0 ? 0.5 * kn * d * d : 0.0) + 0.5 * kt * s * s;
    }
    return v;
  };
  X x0;
  x0 << g.q(), pose;
  const double e = 1e-5;
  X grad;
  Eigen::Matrix<double, 7, 7> H;
  for (int a = 0; a < 7; ++a) {
    X u = X::Zero();
    u[a] = e;
    grad[a] = (potential(x0 + u) - potential(x0 - u)) / (2.0 * e);
    for (int b = 0; b < 7; ++b) {
      X w = X::Zero();
      w[b] = e;
      H(a, b) = (potential(x0 + u + w) - potential(x0 + u - w) - potential(x0 - u + w) + potential(x0 - u - w)) / (4.0 * e * e);
    }
  }
  EXPECT_LT(grad.norm(), 1e-8);  // measured 2.6e-10: the plant rests where the energy is flat
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 7, 7>> es(0.5 * (H + H.transpose()));
  const auto& ev = es.eigenvalues();
  std::printf("potential Hessian eigenvalues: %.3g %.3g %.3g ...\n", ev[0], ev[1], ev[2]);
  EXPECT_LT(ev[0], 0.0);  // measured -2.9e-3
  EXPECT_GT(ev[1], 0.0);  // only one unstable direction
  const X mode = es.eigenvectors().col(0);
  EXPECT_GT(std::abs(mode[6]), 0.9);                 // mostly the object's angle
  EXPECT_NEAR(mode[0] + mode[2], 0.0, 1e-3);         // fingers antisymmetric
  EXPECT_NEAR(mode[1] + mode[3], 0.0, 1e-3);
  EXPECT_GT(std::abs(mode[0]), 0.02);
}

// The saddle seen in the dynamics: 0.01 bar more on finger 2's segment 1 tilts the object and
// rolls it out of the grasp (docs/virtual_rig.md: ~0.4 s).
TEST(GripperRig, AsymmetricOpenLoopGraspTiltsAndDrops) {
  const Grasp gr = grasp();
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  g.reset(gr.q0(), gr.pose(), gr.p());
  Vec<4> p = gr.p();
  p[2] += 0.01;
  g.setCommand(p);
  double max_tilt = 0.0;
  for (int k = 0; k < 1000 && !g.dropped(); ++k) {
    g.advance();
    max_tilt = std::max(max_tilt, std::abs(g.objectPose()[2]));
  }
  EXPECT_TRUE(g.dropped());
  EXPECT_LT(g.dropTime(), 0.6);
  EXPECT_GT(max_tilt, 0.3);
}

// Too little friction: the object slips out and then falls at g. Plausible bugs: the object
// still dragged by a lost contact, the drop never reported.
TEST(GripperRig, SlipperyObjectDropsAndThenFallsFreely) {
  Grasp gr = grasp();
  gr.cfg.contact.friction = 0.05;
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  g.reset(gr.q0(), gr.pose(), gr.p());
  g.setCommand(gr.p());
  int k = 0;
  while (!(g.dropped() && !g.contact(0).in_contact && !g.contact(1).in_contact) && k < 2000) {
    g.advance();
    ++k;
  }
  ASSERT_TRUE(g.dropped());
  EXPECT_GT(g.dropTime(), 0.0);
  EXPECT_GT(g.contact(0).slip_distance, 0.005);
  const Vec3 x1 = g.objectPose(), v1 = g.objectVelocity();
  const double t1 = g.time();
  for (int j = 0; j < 20; ++j) g.advance();
  const double dt = g.time() - t1;
  ASSERT_FALSE(g.contact(0).in_contact || g.contact(1).in_contact);
  EXPECT_NEAR(g.objectPose()[1], x1[1] + v1[1] * dt + 0.5 * 9.81 * dt * dt, 1e-12);
  EXPECT_NEAR(g.objectPose()[0], x1[0] + v1[0] * dt, 1e-12);
}

namespace {

// A grasp run: held, then moved by sine commands for 1 s; the max differences of the object
// pose and the finger angles between `n` (0: automatic) and 16 n sub-steps per 1 ms sample.
void referenceError(int n, double* d_pose, double* d_q) {
  Grasp gr = grasp();
  Grasp fine = gr;
  gr.cfg.finger[0].substeps = gr.cfg.finger[1].substeps = n;
  GripperRig a(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  fine.cfg.finger[0].substeps = fine.cfg.finger[1].substeps = 16 * a.substeps();
  GripperRig b(FingerModel2::thesis(), FingerModel2::thesis(), fine.cfg);
  a.reset(gr.q0(), gr.pose(), gr.p());
  b.reset(gr.q0(), gr.pose(), gr.p());
  *d_pose = *d_q = 0.0;
  for (int k = 0; k < 1000; ++k) {
    a.setCommand(sineCommand(gr, k));
    b.setCommand(sineCommand(gr, k));
    a.advance();
    b.advance();
    *d_pose = std::max(*d_pose, (a.objectPose() - b.objectPose()).head<2>().norm());
    *d_q = std::max(*d_q, (a.q() - b.q()).cwiseAbs().maxCoeff());
  }
  ASSERT_FALSE(a.dropped());
  ASSERT_FALSE(b.dropped());
}

}  // namespace

// The documented accuracy of the default (4 sub-steps per ms) against the same scheme at
// 1/16 of the step (docs/virtual_rig.md). Plausible bugs: a coupling lag of a whole sample,
// the object stepped with stale tips.
TEST(GripperRig, StaggeredSchemeIsWithinItsDocumentedErrorOfA16xFinerRun) {
  double d_pose, d_q;
  referenceError(0, &d_pose, &d_q);
  std::printf("grasp run, automatic sub-steps vs 16x: object %.3g m, finger angles %.3g rad\n", d_pose, d_q);
  EXPECT_LT(d_pose, 5e-5);  // measured 3.3e-5 m
  EXPECT_LT(d_q, 1e-3);     // measured 8.4e-4 rad (2.7e-3 rad at 2 sub-steps/ms)
}

// The fine reference itself against a second integrator: RK4 fingers (automatic sub-steps
// with the contact's stiffness: 24 per ms) on the same grasp run. Plausible bugs: the
// reference converging to a wrong answer (a coupling error that does not shrink with h), the
// RK4 path ignoring the field.
TEST(GripperRig, Rk4FingersAgreeWithTheFineRos2Reference) {
  Grasp rk = grasp();
  Grasp fine = rk;
  rk.cfg.finger[0].integrator = rk.cfg.finger[1].integrator = Method::Rk4;
  fine.cfg.finger[0].substeps = fine.cfg.finger[1].substeps = 64;
  GripperRig a(FingerModel2::thesis(), FingerModel2::thesis(), rk.cfg);
  GripperRig b(FingerModel2::thesis(), FingerModel2::thesis(), fine.cfg);
  a.reset(rk.q0(), rk.pose(), rk.p());
  b.reset(rk.q0(), rk.pose(), rk.p());
  double d_pose = 0.0, d_q = 0.0;
  for (int k = 0; k < 1000; ++k) {
    a.setCommand(sineCommand(rk, k));
    b.setCommand(sineCommand(rk, k));
    a.advance();
    b.advance();
    d_pose = std::max(d_pose, (a.objectPose() - b.objectPose()).head<2>().norm());
    d_q = std::max(d_q, (a.q() - b.q()).cwiseAbs().maxCoeff());
  }
  std::printf("RK4 fingers (%d sub-steps) vs ROS2 at 64: object %.3g m, finger angles %.3g rad\n", a.substeps(), d_pose, d_q);
  EXPECT_GE(a.substeps(), 16);
  EXPECT_LT(d_pose, 2e-6);  // measured 4.8e-7 m
  EXPECT_LT(d_q, 3e-5);     // measured 9.7e-6 rad: 1 % of the default's error
}

// reset(q0): the object at rest midway between the tips, turned to the line between them
// (finger 1's tip minus finger 2's), both contacts anchored where they touch.
TEST(GripperRig, ResetCentresTheObjectOnTheLineBetweenTheTips) {
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), GripperRigConfig{});
  g.reset(Vec<4>(1.0, 0.6, 0.9, 0.9));
  const Vec2 t1 = g.tip(0), t2 = g.tip(1), d = t1 - t2;
  EXPECT_NEAR((g.objectPose().head<2>() - 0.5 * (t1 + t2)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(g.objectPose()[2], std::atan2(d.y(), d.x()), 1e-15);
  EXPECT_NE(d.y(), 0.0);  // a tilted line: the angle is really tested
  EXPECT_EQ(g.objectVelocity(), Vec3::Zero());
  EXPECT_EQ(g.time(), 0.0);
  EXPECT_EQ(g.provides(), unsigned(kSignalAngles | kSignalPressures));  // no cameras: no tip
  EXPECT_FALSE(g.measurement().tips[0].valid);
  EXPECT_FALSE(g.measurement().tips[1].valid);
}

TEST(GripperRig, BadConfigIsRefusedNamingTheKey) {
  auto message = [](const GripperRigConfig& c) -> std::string {
    try {
      GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), c);
    } catch (const InvalidRigConfig& e) {
      return e.what();
    }
    return "";
  };
  GripperRigConfig c;
  c.object.mass = 0.0;
  EXPECT_NE(message(c).find("object.mass"), std::string::npos) << message(c);
  c = {};
  c.contact.friction = -1.0;
  EXPECT_NE(message(c).find("contact.friction"), std::string::npos);
  c = {};
  c.finger[1].sample_rate = 500.0;
  EXPECT_NE(message(c).find("finger2.sample_rate"), std::string::npos);
  c = {};
  c.finger[0].camera.enabled = true;
  c.finger[0].camera.rate = -1.0;
  EXPECT_NE(message(c).find("finger1.camera.rate"), std::string::npos) << message(c);
  c = {};
  c.finger[0].substeps = 2;
  c.finger[1].substeps = 3;
  EXPECT_NE(message(c).find("finger2.substeps"), std::string::npos);
  c = {};
  c.frame.base_separation = 0.0;
  EXPECT_NE(message(c).find("base_separation"), std::string::npos);
}

TEST(GripperRig, AdvanceDoesNotAllocate) {
  const Grasp gr = grasp();
  GripperRig g(FingerModel2::thesis(), FingerModel2::thesis(), gr.cfg);
  g.reset(gr.q0(), gr.pose(), gr.p());
  g.advance();
  EXPECT_EQ(test::heapAllocationsDuring([&] {
              for (int k = 0; k < 200; ++k) {
                g.setCommand(sineCommand(gr, k));
                g.advance();
              }
            }),
            0);
}
