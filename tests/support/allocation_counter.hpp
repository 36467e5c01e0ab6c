#pragma once
// Counts heap allocations by replacing the global operator new, for the tests that check a step
// loop allocates nothing. Include it in exactly one file of a test executable. Under the
// sanitizers, which replace operator new themselves, counting is off (allocation_counting()).
#include <atomic>
#include <cstdlib>
#include <new>

namespace hysim::test {

inline std::atomic<long> allocation_count{0};

/// Heap allocations so far (0 forever when counting is off).
inline long heap_allocations() { return allocation_count.load(); }

inline constexpr bool allocation_counting() {
#ifdef HYSIM_SANITIZED
  return false;
#else
  return true;
#endif
}

}  // namespace hysim::test

#ifndef HYSIM_SANITIZED
void* operator new(std::size_t size) {
  ++hysim::test::allocation_count;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif
