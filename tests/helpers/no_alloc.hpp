// No-allocation guard: fails the current test when code inside its scope allocates.
//
// Every test executable links tests/helpers/no_alloc.cpp, which replaces the global
// operator new / new[] (all overloads) and, outside AddressSanitizer builds, malloc, calloc,
// realloc, memalign, aligned_alloc and posix_memalign, forwarding to glibc. While a
// NoAllocationScope is alive on a thread, each call made *on that thread* is counted; at the
// end of the scope a non-zero count is reported as a test failure naming the scope.
// Under ASan (preset `asan`) only operator new is counted, because ASan owns malloc;
// `malloc_is_counted()` says which.
//
//   { ringguard::test::NoAllocationScope guard("estimator step");  step(...); }
//   EXPECT_NO_ALLOCATION(step(...));
#pragma once

#include <cstddef>

namespace ringguard::test {

class NoAllocationScope {
 public:
  explicit NoAllocationScope(const char* what = "scope") noexcept;
  ~NoAllocationScope();
  NoAllocationScope(const NoAllocationScope&) = delete;
  NoAllocationScope& operator=(const NoAllocationScope&) = delete;

  /// Allocations counted so far in this scope.
  [[nodiscard]] std::size_t allocations() const noexcept;

 private:
  const char* what_;
  std::size_t start_;
};

/// Whether malloc & co. are intercepted in this build (false under ASan).
[[nodiscard]] bool malloc_is_counted() noexcept;

/// Allocations ever counted on this thread while a scope was active (for the guard's own test).
[[nodiscard]] std::size_t counted_allocations_on_this_thread() noexcept;

}  // namespace ringguard::test

#define EXPECT_NO_ALLOCATION(statement)                                  \
  do {                                                                   \
    ::ringguard::test::NoAllocationScope rg_no_alloc_guard_(#statement); \
    statement;                                                           \
  } while (false)
