#pragma once
// Counts every heap allocation of the test executable, for the tests that check a step loop
// allocates nothing. The counting allocator itself is allocation_counter.cpp, linked into every
// test executable outside the sanitizers (tests/CMakeLists.txt); include this header to read it.
//
// It interposes the C allocator (malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign,
// valloc, pvalloc; free is counted apart), forwarding to glibc's own entry points (__libc_malloc
// ...), which glibc documents as the way to replace malloc. An executable's definitions win over
// libc's for every shared library too, so this sees what operator new (plain and aligned, in
// libstdc++), Eigen (aligned_malloc is malloc on glibc), SUNDIALS and CSDP allocate: all of them
// end in these functions. operator new is not replaced, so nothing is counted twice.
//
// Under the sanitizers, which interpose the allocator themselves, there is nothing to count:
// allocation tests open with HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS(), which prints the skip
// marker that tests/CMakeLists.txt gives ctest as SKIP_REGULAR_EXPRESSION and returns, so ctest
// reports them as skipped, not passed.
//
//   TEST_CASE("the loop allocates nothing") {
//     HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
//     const long before = hysim::test::heap_allocations();
//     run();
//     CHECK(hysim::test::heap_allocations() == before);
//   }
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>

namespace hysim::test {

inline std::atomic<long> allocation_count{0};
inline std::atomic<long> free_count{0};

inline void count_allocation() { allocation_count.fetch_add(1, std::memory_order_relaxed); }

/// Allocations (malloc and its kin, whoever called them) so far; 0 forever when counting is off.
inline long heap_allocations() { return allocation_count.load(std::memory_order_relaxed); }
/// Calls to free() with a non-null pointer so far; 0 forever when counting is off.
inline long heap_frees() { return free_count.load(std::memory_order_relaxed); }

inline constexpr bool allocation_counting() {
#ifdef HYSIM_SANITIZED
  return false;
#else
  return true;
#endif
}

/// The marker ctest reads as "skipped" (tests/CMakeLists.txt, SKIP_REGULAR_EXPRESSION).
inline constexpr const char* skip_marker = "HYSIM_TEST_SKIPPED";

inline void report_skipped(const char* why) {
  std::printf("%s: %s\n", skip_marker, why);
  std::fflush(stdout);
}

}  // namespace hysim::test

#define HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS()                                                   \
  do {                                                                                             \
    if (!::hysim::test::allocation_counting()) {                                                   \
      ::hysim::test::report_skipped("allocation counting is off under the sanitizers, which "      \
                                    "interpose malloc themselves");                                \
      return;                                                                                      \
    }                                                                                              \
  } while (false)
