// Integrator steps and the regressor with preallocated Data allocate nothing, for N = 2 and
// Dynamic (finger_data.hpp, rk4.hpp). Counted by the malloc interposer (heap_allocations.hpp),
// which also sees allocations inside softgrip_model's own translation units.
#include <gtest/gtest.h>

#include "../heap_allocations.hpp"
#include "softgrip/model.hpp"

using namespace softgrip;
using softgrip::test::heapAllocationsDuring;

TEST(NoAllocation, Rk4StepOfTwoSegmentFingerDoesNotAllocate) {
  const auto model = FingerModel2::thesis();
  FingerData2 data(model);
  Rk42 rk4(2);
  FingerStateT<2> x{Vec<2>(0.3, 0.5), Vec<2>(0.1, 0.0)};
  const Vec<2> p(1.0, 0.8);
  EXPECT_EQ(heapAllocationsDuring([&] {
              for (int k = 0; k < 10; ++k) rk4.step(model, data, x, p, Vec2(0.01, 0.0), 1e-4);
              dynamicRegressor(model, data, x.q, x.dq, x.dq, x.dq);
            }),
            0);
}

TEST(NoAllocation, DynamicSizeStepWithPreallocatedDataDoesNotAllocate) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  Rk4 rk4(2);
  FingerStateT<Dynamic> x{Eigen::VectorXd::Constant(2, 0.3), Eigen::VectorXd::Zero(2)};
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(2, 1.0);
  EXPECT_EQ(heapAllocationsDuring([&] {
              for (int k = 0; k < 10; ++k) rk4.step(model, data, x, p, Vec2::Zero(), 1e-4);
              dynamicRegressor(model, data, x.q, x.dq, x.dq, x.dq);
            }),
            0);
}

TEST(NoAllocation, Ros2StepOfTwoSegmentFingerDoesNotAllocate) {
  const auto model = FingerModel2::thesis();
  FingerData2 data(model);
  Ros22 ros2(2);
  FingerStateT<2> x{Vec<2>(0.3, 0.5), Vec<2>(0.1, 0.0)};
  EXPECT_EQ(heapAllocationsDuring([&] {
              for (int k = 0; k < 10; ++k)
                ros2.stepWithForce(model, data, x, Vec<2>(1.0, 0.8), ConstantTipForce{}, 1e-3,
                                   Mat2::Identity() * 200.0, Mat2::Identity() * 0.5);
            }),
            0);
}

TEST(NoAllocation, Ros2StepWithContactOfDynamicSizeDoesNotAllocate) {
  const auto model = FingerModel::thesis();
  FingerData data(model);
  Ros2 ros2(2);
  FingerStateT<Dynamic> x{Eigen::VectorXd::Constant(2, 0.3), Eigen::VectorXd::Zero(2)};
  const Eigen::VectorXd p = Eigen::VectorXd::Constant(2, 1.0);
  Mat2 K;
  K << 200.0, 0.0, 0.0, 0.0;  // wall normal along x
  EXPECT_EQ(heapAllocationsDuring([&] {
              for (int k = 0; k < 10; ++k)
                ros2.stepWithForce(model, data, x, p, ConstantTipForce{}, 1e-3, K, 0.002 * K);
            }),
            0);
}
