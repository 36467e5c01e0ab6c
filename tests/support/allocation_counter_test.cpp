// The allocation counter sees every way the code under test allocates: Eigen (malloc underneath),
// a raw malloc / calloc / realloc, posix_memalign and aligned_alloc (SUNDIALS, aligned new), plain
// and aligned operator new. Without this, "the loop allocates nothing" could mean "the counter saw
// nothing".
#include <catch2/catch.hpp>

#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "allocation_counter.hpp"
#include "hysim/core/types.hpp"

namespace {

// Keeps the optimiser from eliding an allocation/free pair whose memory is never read.
void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

template <class F>
long allocations_in(F&& f) {
  const long before = hysim::test::heap_allocations();
  f();
  return hysim::test::heap_allocations() - before;
}

struct alignas(64) CacheLine {
  double values[8];
};

}  // namespace

TEST_CASE("the allocation counter sees Eigen, malloc and its kin, and operator new", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();

  CHECK(allocations_in([] {
          hysim::Vector v = hysim::Vector::Zero(100);
          escape(v.data());
        }) == 1);
  CHECK(allocations_in([] {
          Eigen::MatrixXd a = Eigen::MatrixXd::Identity(8, 8);
          Eigen::MatrixXd b = a * a;  // the product's temporary and b
          escape(b.data());
        }) >= 2);
  CHECK(allocations_in([] {
          void* p = std::malloc(24);
          escape(p);
          std::free(p);
        }) == 1);
  CHECK(allocations_in([] {
          void* p = std::calloc(3, 8);
          escape(p);
          p = std::realloc(p, 4096);
          escape(p);
          std::free(p);
        }) == 2);
  CHECK(allocations_in([] {
          void* p = nullptr;
          REQUIRE(posix_memalign(&p, 64, 256) == 0);
          escape(p);
          std::free(p);
          p = std::aligned_alloc(64, 256);
          escape(p);
          std::free(p);
        }) == 2);
  CHECK(allocations_in([] {
          auto owned = std::make_unique<double>(1.0);
          escape(owned.get());
          auto aligned = std::make_unique<CacheLine>();  // aligned operator new
          escape(aligned.get());
          std::vector<int> grows;
          grows.reserve(10);
          escape(grows.data());
        }) == 3);
}

TEST_CASE("the allocation counter counts frees apart and no allocation is counted twice", "[allocation]") {
  HYSIM_SKIP_UNLESS_COUNTING_ALLOCATIONS();
  const long frees_before = hysim::test::heap_frees();
  const long used = allocations_in([] {
    auto* p = new double[16];
    escape(p);
    delete[] p;
  });
  CHECK(used == 1);
  CHECK(hysim::test::heap_frees() - frees_before == 1);
}
