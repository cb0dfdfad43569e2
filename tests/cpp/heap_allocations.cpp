// Interposition of glibc's allocator for the test executable that links this file (see
// heap_allocations.hpp). Each entry point counts, then forwards to glibc's own implementation
// (__libc_*), so memory stays compatible with free().
#include "heap_allocations.hpp"

#include <cerrno>
#include <cstddef>

namespace {
// Zero-initialised, trivially destructible thread-local in the executable: static TLS, so
// reading it never allocates (no recursion into malloc).
thread_local long t_allocations = 0;
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);

void* malloc(std::size_t n) {
  ++t_allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  ++t_allocations;
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  ++t_allocations;
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  ++t_allocations;
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  ++t_allocations;
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr && n != 0) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t n) {
  ++t_allocations;
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) {
  ++t_allocations;
  return __libc_pvalloc(n);
}
}  // extern "C"

namespace softgrip::test {
long heapAllocationsOnThisThread() { return t_allocations; }
}  // namespace softgrip::test
