// studies/cli/allocation_counter.cpp: the counting malloc of allocation_counter.h (glibc,
// not under AddressSanitizer): every call is passed to glibc's own allocator and counted
// while g_count_allocations is set.
#include "studies/cli/allocation_counter.h"

#include <cstddef>

#ifdef RQ_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void __libc_free(void* p);
}
extern "C" void* malloc(size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(size);
}
extern "C" void* calloc(size_t n, size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, size_t size) noexcept {
  if (g_count_allocations.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, size);
}
extern "C" void free(void* p) noexcept { __libc_free(p); }
#endif
