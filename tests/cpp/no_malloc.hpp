// Include FIRST in a test translation unit that checks "no heap allocation in a step".
// Eigen then routes every allocation through check_that_malloc_is_allowed(), and this
// eigen_assert turns a forbidden one into an exception the test can see (also in Release).
#pragma once

#include <stdexcept>

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) \
  do {                  \
    if (!(x)) throw std::logic_error("Eigen assertion failed: " #x); \
  } while (false)

#include <Eigen/Core>

namespace softgrip::test {
/// RAII: heap allocation through Eigen is an error while this lives.
struct ForbidEigenMalloc {
  ForbidEigenMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~ForbidEigenMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
};
}  // namespace softgrip::test
