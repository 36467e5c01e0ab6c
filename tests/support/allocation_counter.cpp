// The counting allocator of allocation_counter.hpp: the C allocator's entry points, each counting
// and forwarding to glibc's own (__libc_malloc ...). Linked into every test executable, and only
// outside the sanitizers, which interpose malloc themselves (tests/CMakeLists.txt).
#include "allocation_counter.hpp"

#ifndef HYSIM_SANITIZED
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
void* __libc_valloc(std::size_t size) noexcept;
void* __libc_pvalloc(std::size_t size) noexcept;
void __libc_free(void* p) noexcept;

void* malloc(std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept {
  if (p != nullptr) hysim::test::free_count.fetch_add(1, std::memory_order_relaxed);
  __libc_free(p);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_memalign(alignment, size);
}
void* valloc(std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_valloc(size);
}
void* pvalloc(std::size_t size) noexcept {
  hysim::test::count_allocation();
  return __libc_pvalloc(size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  hysim::test::count_allocation();
  // POSIX: a power of two that is a multiple of sizeof(void*); *out is untouched on failure.
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif
