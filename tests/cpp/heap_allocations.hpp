// The one heap-allocation detector of the C++ tests. Every test that claims "allocates
// nothing" links tests/cpp/heap_allocations.cpp, which interposes the C allocator (malloc,
// calloc, realloc, memalign, posix_memalign, aligned_alloc, valloc, pvalloc) for the whole
// executable. operator new and Eigen's aligned allocator both end in one of these, and code
// compiled elsewhere (the softgrip libraries, glibc itself) is seen too, unlike
// EIGEN_RUNTIME_NO_MALLOC, which only checks code compiled with it. Counts are per thread, so
// gtest's or a helper thread's allocations do not disturb a measurement on the calling thread.
// tests/cpp/test_heap_allocations.cpp proves that new, malloc and an Eigen dynamic temporary
// are all caught.
#pragma once

namespace softgrip::test {

/// Heap allocations made by the calling thread since it started.
long heapAllocationsOnThisThread();

/// Heap allocations made by the calling thread while f() runs.
template <class F>
long heapAllocationsDuring(F&& f) {
  const long before = heapAllocationsOnThisThread();
  f();
  return heapAllocationsOnThisThread() - before;
}

}  // namespace softgrip::test
