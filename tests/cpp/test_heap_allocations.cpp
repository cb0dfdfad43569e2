// The allocation detector must catch every way a hot path could allocate: operator new, a
// plain malloc, an Eigen dynamic-size temporary, and an allocation inside a library compiled
// without any test instrumentation. A detector that missed one of these (e.g. one that replaced
// only operator new, which Eigen never calls) would let "allocates nothing" tests pass falsely.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "heap_allocations.hpp"
#include "softgrip/model.hpp"

using softgrip::test::heapAllocationsDuring;

namespace {
// Volatile sinks: without them the compiler may delete a malloc/free or new/delete pair.
void* volatile g_pointer_sink = nullptr;
volatile double g_value_sink = 0.0;
}  // namespace

TEST(HeapAllocations, CatchesOperatorNew) {
  EXPECT_GE(heapAllocationsDuring([] {
              int* p = new int(3);
              g_pointer_sink = p;
              delete p;
            }),
            1);
  EXPECT_GE(heapAllocationsDuring([] { g_value_sink = double(std::make_unique<double[]>(7)[2]); }),
            1);
}

TEST(HeapAllocations, CatchesMallocCallocRealloc) {
  EXPECT_EQ(heapAllocationsDuring([] {
              void* p = std::malloc(24);
              g_pointer_sink = p;
              std::free(p);
            }),
            1);
  EXPECT_EQ(heapAllocationsDuring([] {
              void* p = std::calloc(3, 8);
              g_pointer_sink = p;
              p = std::realloc(p, 4096);
              g_pointer_sink = p;
              std::free(p);
            }),
            2);
}

// The bug the old operator-new counter missed: a dynamic Eigen temporary in step().
TEST(HeapAllocations, CatchesAnEigenDynamicTemporary) {
  const Eigen::MatrixXd Y = Eigen::MatrixXd::Random(2, 6);
  const Eigen::VectorXd s = Eigen::VectorXd::Random(2);
  const long n = heapAllocationsDuring([&] {
    Eigen::VectorXd y = Y.transpose() * s;
    g_value_sink = y.sum();
  });
  EXPECT_GE(n, 1);
}

// Allocation inside the softgrip libraries (compiled without test macros) is seen as well.
TEST(HeapAllocations, CatchesAllocationInsideTheLibraries) {
  // FingerModelT<Dynamic>::thesis() is compiled in softgrip_model and fills dynamic vectors.
  EXPECT_GE(heapAllocationsDuring([] {
              const auto model = softgrip::FingerModel::thesis();
              g_value_sink = model.stiffness[0];
            }),
            1);
}

TEST(HeapAllocations, CountsOnlyTheCallingThread) {
  // Allocations on this thread while another thread makes `vectors` allocations.
  auto with_other_thread = [](int vectors) {
    return heapAllocationsDuring([vectors] {
      std::thread other([vectors] {
        for (int i = 0; i < vectors; ++i) {
          std::vector<double> v(1000, 1.0);
          g_value_sink = v[3];
        }
      });
      other.join();
    });
  };
  with_other_thread(1);  // the process's first thread allocates once more (its setup)
  // Creating the thread allocates on this thread (its state); the other thread's 100
  // allocations are not counted, so a helper thread cannot make a hot path look guilty.
  EXPECT_EQ(with_other_thread(100), with_other_thread(0));
}

TEST(HeapAllocations, FixedSizeEigenArithmeticDoesNotAllocate) {
  const Eigen::Matrix<double, 2, 6> Y = Eigen::Matrix<double, 2, 6>::Random();
  const Eigen::Vector2d s = Eigen::Vector2d::Random();
  EXPECT_EQ(heapAllocationsDuring([&] {
              Eigen::Matrix<double, 6, 1> y = Y.transpose() * s;
              g_value_sink = y.sum();
            }),
            0);
}
