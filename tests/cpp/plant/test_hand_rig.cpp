// A hand of K fingers: its frame against the two-finger gripper's (an independent formula),
// its rig against K single-finger rigs and against the gripper rig without an object (to the
// bit), and its stacking and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "softgrip/model/gripper_frame.hpp"
#include "softgrip/plant/gripper_rig.hpp"
#include "softgrip/plant/hand_rig.hpp"
#include "../heap_allocations.hpp"

using namespace softgrip;

namespace {

FingerModelT<2> otherFinger() {
  FingerModelT<2> f = FingerModelT<2>::thesis();
  f.length *= 0.8;
  f.stiffness *= 1.3;
  f.alpha *= 0.9;
  return f;
}

// Commands that excite every chamber differently: finger i, segment j at period k.
Vec<Dynamic> command(int K, int k) {
  Vec<Dynamic> p(2 * K);
  for (int i = 0; i < 2 * K; ++i) p[i] = 0.6 + 0.5 * std::sin(0.01 * k * (i + 1) + i);
  return p;
}

}  // namespace

TEST(HandFrame, GripperIsTheTwoFingerGrippersFrame) {
  const GripperFrame g{0.17};
  const HandFrame h = HandFrame::gripper(0.17);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec2 p(u(rng), u(rng));
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(h.pointToHand(i, p), g.pointToGripper(i, p));
      EXPECT_EQ(h.pointToFinger(i, p), g.pointToFinger(i, p));
      EXPECT_EQ(h.vectorToHand(i, p), GripperFrame::vectorToGripper(i, p));
    }
  }
}

TEST(HandFrame, PlacesATurnedFingerByItsBasePose) {
  // A finger at (0.01, 0.02) turned by +90 degrees: its x (bending direction) is the hand's +y,
  // its y (along the unbent finger) the hand's -x. Mirrored, its x is the hand's -y.
  const HandFrame h({{Vec2(0.01, 0.02), M_PI / 2, false}, {Vec2(0.01, 0.02), M_PI / 2, true}});
  const Vec2 a = h.pointToHand(0, Vec2(0.003, 0.1));
  EXPECT_NEAR(a.x(), 0.01 - 0.1, 1e-15);
  EXPECT_NEAR(a.y(), 0.02 + 0.003, 1e-15);
  const Vec2 b = h.pointToHand(1, Vec2(0.003, 0.1));
  EXPECT_NEAR(b.x(), 0.01 - 0.1, 1e-15);
  EXPECT_NEAR(b.y(), 0.02 - 0.003, 1e-15);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR((h.rotation(i).transpose() * h.rotation(i) - Mat2::Identity()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((h.pointToFinger(i, h.pointToHand(i, Vec2(0.3, -0.2))) - Vec2(0.3, -0.2)).norm(), 0.0, 1e-15);
  }
}

TEST(HandFrame, RefusesNoFingersTooManyAndNonFinitePoses) {
  EXPECT_THROW(HandFrame(std::vector<FingerPlacement>{}), std::invalid_argument);
  EXPECT_THROW(HandFrame(std::vector<FingerPlacement>(kMaxFingers + 1)), std::invalid_argument);
  EXPECT_THROW(HandFrame({{Vec2(NAN, 0.0), 0.0, false}}), std::invalid_argument);
  EXPECT_THROW(HandFrame::opposed(2, 1, 0.0), std::invalid_argument);
}

TEST(HandModel, StacksFingerMajorAndTurnsGravityIntoEachFinger) {
  const HandFrame frame({{Vec2::Zero(), 0.0, false}, {Vec2::Zero(), M_PI / 2, false}, {Vec2::Zero(), 0.0, true}});
  const HandModelT<2> hand({FingerModelT<2>::thesis(), otherFinger(), FingerModelT<2>::thesis()}, frame,
                           Vec2(0.0, 9.81));
  EXPECT_EQ(hand.fingers(), 3);
  EXPECT_EQ(hand.segments(), 2);
  EXPECT_EQ(hand.n(), 6);
  EXPECT_EQ(hand.index(2, 1), 5);
  EXPECT_EQ(hand.channelName(3), "f2s2");
  EXPECT_EQ(hand.finger(0).gravity, Vec2(0.0, 9.81));
  // Finger 2's frame is turned +90 degrees: the hand's +y is its +x.
  EXPECT_NEAR((hand.finger(1).gravity - Vec2(9.81, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(hand.finger(2).gravity, Vec2(0.0, 9.81));
}

TEST(HandModel, RefusesFingersThatDisagreeWithTheFrameOrEachOther) {
  EXPECT_THROW(HandModelT<Dynamic>({FingerModelT<Dynamic>::thesis()}, HandFrame::gripper(0.2)), InvalidParameter);
  FingerModelT<Dynamic> three = FingerModelT<Dynamic>::thesis();
  for (Vec<Dynamic>* v : {&three.length, &three.mass, &three.stiffness, &three.damping, &three.alpha})
    v->conservativeResize(3), (*v)[2] = (*v)[1];
  try {
    HandModelT<Dynamic>({FingerModelT<Dynamic>::thesis(), three}, HandFrame::gripper(0.2));
    FAIL() << "no throw";
  } catch (const InvalidParameter& e) {
    EXPECT_NE(std::string(e.what()).find("finger 2 has 3 segments"), std::string::npos) << e.what();
  }
}

// Fingers that do not touch are K independent virtual rigs: each finger of a three-finger hand
// must be, to the bit, a single virtual rig with its model, config and commands.
TEST(HandRig, EachFingerIsASingleVirtualRigToTheBit) {
  const HandModelT<2> hand({FingerModelT<2>::thesis(), otherFinger(), FingerModelT<2>::thesis()},
                           HandFrame::opposed(2, 1, 0.12));
  HandRigConfig cfg;
  HandRigT<2> rig(hand, cfg);
  const HandRigConfig used = cfg.resolved(3);
  std::vector<VirtualRigT<2>> alone;
  for (int i = 0; i < 3; ++i) alone.emplace_back(hand.finger(i), used.finger[std::size_t(i)]);
  Vec<Dynamic> q0(6);
  q0 << 0.1, 0.2, 0.0, 0.3, -0.1, 0.05;
  rig.reset(q0);
  for (int i = 0; i < 3; ++i) alone[std::size_t(i)].reset(q0.segment<2>(2 * i));
  for (int k = 0; k < 300; ++k) {
    const Vec<Dynamic> p = command(3, k);
    rig.setCommand(p);
    for (int i = 0; i < 3; ++i) alone[std::size_t(i)].setCommand(p.segment<2>(2 * i));
    rig.advance();
    for (auto& a : alone) a.advance();
  }
  for (int i = 0; i < 3; ++i) {
    const VirtualRigT<2>& a = alone[std::size_t(i)];
    EXPECT_EQ(rig.q().segment<2>(2 * i), a.q()) << "finger " << i + 1;
    EXPECT_EQ(rig.measurement().q.segment<2>(2 * i), a.measurement().q) << "finger " << i + 1;
    EXPECT_EQ(rig.measurement().p.segment<2>(2 * i), a.measurement().p) << "finger " << i + 1;
    EXPECT_EQ(rig.tip().segment<2>(2 * i), hand.frame().pointToHand(i, a.tip())) << "finger " << i + 1;
  }
  EXPECT_EQ(rig.time(), alone[0].time());
  const Vec<Dynamic> p = command(3, 0);
  EXPECT_EQ(test::heapAllocationsDuring([&] {
              rig.setCommand(p);
              rig.advance();
            }),
            0);
  // The fingers' default seeds differ, so does their noise.
  EXPECT_NE(rig.measurement().q[0] - rig.q()[0], rig.measurement().q[4] - rig.q()[4]);
}

TEST(HandRig, TwoFingersAreTheGripperRigWithoutItsObjectToTheBit) {
  const double sep = 0.15;
  GripperRigConfig gcfg;
  gcfg.frame.base_separation = sep;
  gcfg.object_enabled = false;
  gcfg.finger[1].seed = 2;
  GripperRig gripper(FingerModelT<2>::thesis(), otherFinger(), gcfg);
  HandRigConfig hcfg;
  hcfg.finger = {gcfg.finger[0], gcfg.finger[1]};
  HandRigT<2> hand(HandModelT<2>({FingerModelT<2>::thesis(), otherFinger()}, HandFrame::gripper(sep)), hcfg);
  Vec<4> q0(0.2, 0.1, 0.3, 0.0);
  gripper.reset(q0);
  hand.reset(Vec<Dynamic>(q0));
  for (int k = 0; k < 300; ++k) {
    const Vec<Dynamic> p = command(2, k);
    gripper.setCommand(Vec<4>(p));
    hand.setCommand(p);
    gripper.advance();
    hand.advance();
  }
  EXPECT_EQ(Vec<Dynamic>(gripper.q()), hand.q());
  EXPECT_EQ(Vec<Dynamic>(gripper.measurement().q), hand.measurement().q);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(gripper.tip(i), Vec2(hand.tip().segment<2>(2 * i)));
}

// Each finger's camera sample reaches the hand's measurement in the hand frame: placed by the
// pose formula of docs/conventions.md written out here (base + R(angle) M local), not the
// frame's code; a finger without a camera gives an invalid tip; the tips are provided only
// when every finger has a camera. Two fingers with cameras give the gripper rig's tips.
TEST(HandRig, EachCameraTipIsInTheHandFrameAndOnlyAllCamerasProvideTheTips) {
  const std::vector<FingerPlacement> poses = {{Vec2(0.03, -0.01), 0.4, true}, {Vec2(-0.02, 0.0), -0.3, false},
                                              {Vec2(0.0, 0.05), 1.2, true}};
  const HandModelT<2> hand({FingerModelT<2>::thesis(), otherFinger(), FingerModelT<2>::thesis()}, HandFrame(poses));
  HandRigConfig cfg = HandRigConfig{}.resolved(3);
  cfg.finger[0].camera.enabled = cfg.finger[2].camera.enabled = true;
  HandRigT<2> rig(hand, cfg);
  EXPECT_EQ(rig.provides(), unsigned(kSignalAngles | kSignalPressures));  // finger 2 has none
  Vec<Dynamic> q0(6);
  q0 << 0.1, 0.2, 0.0, 0.3, -0.1, 0.05;
  rig.reset(q0);
  int valid = 0;
  for (int k = 0; k < 200; ++k) {
    rig.setCommand(command(3, k));
    rig.advance();
    for (int i : {0, 2}) {
      const TipSample& local = rig.finger(i).measurement().tips[0];
      const TipSample& s = rig.measurement().tips[std::size_t(i)];
      ASSERT_EQ(s.valid, local.valid);
      ASSERT_EQ(s.seq, local.seq);
      ASSERT_EQ(s.t, local.t);
      if (!s.valid) continue;
      ++valid;
      const FingerPlacement& f = poses[std::size_t(i)];
      const double c = std::cos(f.angle), sn = std::sin(f.angle), mx = f.mirrored ? -local.x.x() : local.x.x();
      const Vec2 want = f.base + Vec2(c * mx - sn * local.x.y(), sn * mx + c * local.x.y());
      EXPECT_NEAR((s.x - want).norm(), 0.0, 1e-15) << "finger " << i + 1 << " period " << k;
    }
    EXPECT_FALSE(rig.measurement().tips[1].valid);
    for (std::size_t f = 3; f < std::size_t(kMaxFingers); ++f) EXPECT_FALSE(rig.measurement().tips[f].valid);
  }
  EXPECT_GT(valid, 10);
  cfg.finger[1].camera.enabled = true;
  EXPECT_EQ(HandRigT<2>(hand, cfg).provides(), unsigned(kSignalAngles | kSignalPressures | kSignalTip));

  GripperRigConfig gcfg;
  gcfg.object_enabled = false;
  gcfg.finger[1].seed = 2;
  for (auto& f : gcfg.finger) f.camera.enabled = true;
  GripperRig gripper(FingerModelT<2>::thesis(), otherFinger(), gcfg);
  HandRigConfig hcfg;
  hcfg.finger = {gcfg.finger[0], gcfg.finger[1]};
  HandRigT<2> two(HandModelT<2>({FingerModelT<2>::thesis(), otherFinger()}, HandFrame::gripper(0.2)), hcfg);
  gripper.reset(Vec<4>(0.2, 0.1, 0.3, 0.0));
  two.reset(Vec<Dynamic>(Vec<4>(0.2, 0.1, 0.3, 0.0)));
  for (int k = 0; k < 100; ++k) {
    gripper.setCommand(Vec<4>(command(2, k)));
    two.setCommand(command(2, k));
    gripper.advance();
    two.advance();
    for (std::size_t i = 0; i < 2; ++i) {
      ASSERT_EQ(two.measurement().tips[i].valid, gripper.measurement().tips[i].valid);
      if (two.measurement().tips[i].valid) ASSERT_EQ(two.measurement().tips[i].x, gripper.measurement().tips[i].x);
    }
  }
}

TEST(HandRig, RefusesWrongSizesAndNamesTheFingerOfABadConfig) {
  HandRigT<2> rig(HandModelT<2>({FingerModelT<2>::thesis(), FingerModelT<2>::thesis()}, HandFrame::gripper(0.2)),
                  HandRigConfig{});
  EXPECT_THROW(rig.setCommand(Vec<Dynamic>::Zero(3)), std::invalid_argument);
  EXPECT_THROW(rig.reset(Vec<Dynamic>::Zero(2)), std::invalid_argument);
  HandRigConfig bad;
  bad.finger.resize(2);
  bad.finger[1].flex_noise = -1.0;
  try {
    HandRigT<2>(HandModelT<2>({FingerModelT<2>::thesis(), FingerModelT<2>::thesis()}, HandFrame::gripper(0.2)), bad);
    FAIL() << "no throw";
  } catch (const InvalidRigConfig& e) {
    EXPECT_NE(std::string(e.what()).find("finger2.flex_noise"), std::string::npos) << e.what();
  }
  bad.finger[1] = VirtualRigConfig{};
  bad.finger[1].sample_rate = 500.0;
  EXPECT_THROW(HandRigT<2>(HandModelT<2>({FingerModelT<2>::thesis(), FingerModelT<2>::thesis()},
                                         HandFrame::gripper(0.2)), bad),
               InvalidRigConfig);
}
