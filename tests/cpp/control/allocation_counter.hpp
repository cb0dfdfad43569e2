// Counts heap allocations (global operator new) so tests can assert that a control step
// allocates nothing.
#pragma once

#include <cstddef>

namespace softgrip::test {
/// Allocations since program start (all threads).
std::size_t allocationCount();
}  // namespace softgrip::test
