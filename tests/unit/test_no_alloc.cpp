// The no-allocation guard must catch allocations (else every no-malloc test is hollow).
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "no_alloc.hpp"

namespace {

using ringguard::test::NoAllocationScope;

// Called through volatile pointers so the compiler cannot elide the allocation.
void* (*volatile g_malloc)(std::size_t) = &std::malloc;
void (*volatile g_free)(void*) = &std::free;

void* (*volatile g_new)(std::size_t) = static_cast<void* (*)(std::size_t)>(&::operator new);
void (*volatile g_delete)(void*) noexcept =
    static_cast<void (*)(void*) noexcept>(&::operator delete);

// A new-expression pair may be elided by the optimiser (C++14 [expr.new]/10), so call the
// allocation function through a volatile pointer.
void allocate_with_new() {
  void* p = g_new(64);
  g_delete(p);
}

TEST(NoAllocationGuard, CatchesOperatorNew) {
  EXPECT_NONFATAL_FAILURE(
      {
        NoAllocationScope guard("new[]");
        allocate_with_new();
      },
      "heap allocation");
}

TEST(NoAllocationGuard, CatchesVectorGrowth) {
  EXPECT_NONFATAL_FAILURE(
      {
        NoAllocationScope guard("vector");
        std::vector<double> v;
        v.resize(1000, 1.0);
        volatile double sink = v[999];
        (void)sink;
      },
      "vector");
}

TEST(NoAllocationGuard, CatchesMalloc) {
  if (!ringguard::test::malloc_is_counted()) GTEST_SKIP() << "ASan owns malloc in this build";
  EXPECT_NONFATAL_FAILURE(
      {
        NoAllocationScope guard("malloc");
        void* p = g_malloc(64);
        g_free(p);
      },
      "1 heap allocation");
}

TEST(NoAllocationGuard, CountsEachAllocation) {
  NoAllocationScope* outer = nullptr;
  std::size_t seen = 0;
  EXPECT_NONFATAL_FAILURE(
      {
        NoAllocationScope guard("three");
        outer = &guard;
        allocate_with_new();
        allocate_with_new();
        allocate_with_new();
        seen = outer->allocations();
      },
      "3 heap allocation");
  EXPECT_EQ(seen, 3U);
}

TEST(NoAllocationGuard, QuietWhenNothingAllocates) {
  double acc = 0.0;
  EXPECT_NO_ALLOCATION({
    double buf[64];
    for (int i = 0; i < 64; ++i) buf[i] = i * 0.5;
    for (double b : buf) acc += b;
  });
  EXPECT_DOUBLE_EQ(acc, 1008.0);
}

TEST(NoAllocationGuard, OutsideAScopeNothingIsCounted) {
  const std::size_t before = ringguard::test::counted_allocations_on_this_thread();
  allocate_with_new();
  std::string s(1000, 'x');
  EXPECT_EQ(ringguard::test::counted_allocations_on_this_thread(), before);
}

}  // namespace
