// studies/cli/allocation_counter.h: counts the process's heap allocations, for the tests that
// hold a method to zero allocations a step and for `railquake bench jacobian`. glibc only, and not under AddressSanitizer
// (which owns malloc; RQ_COUNT_ALLOCATIONS is then undefined and such a test skips): every
// malloc, calloc and realloc is counted while g_count_allocations is set (operator new,
// Eigen and SUNDIALS all allocate through malloc). The counting malloc itself is defined
// once, in studies/cli/allocation_counter.cpp, an object library (railquake_allocation_counter)
// linked into the two programs that count: railquake and the test program.
#pragma once

#include <atomic>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RQ_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define RQ_TEST_ASAN 1
#endif
#if defined(__GLIBC__) && !defined(RQ_TEST_ASAN)
#define RQ_COUNT_ALLOCATIONS 1
#endif

inline std::atomic<bool> g_count_allocations{false};
inline std::atomic<long> g_allocations{0};
