// Replacement allocation functions that count calls made inside a NoAllocationScope.
#include "no_alloc.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define RINGGUARD_COUNT_MALLOC 0
#else
#define RINGGUARD_COUNT_MALLOC 1
#endif

namespace {
// Initial-exec TLS in the executable: reading these never allocates.
thread_local int t_active_scopes = 0;
thread_local std::size_t t_counted = 0;

inline void note_allocation() noexcept {
  if (t_active_scopes > 0) ++t_counted;
}
}  // namespace

#if RINGGUARD_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}  // extern "C"
#endif

namespace {
// Uncounted allocation for operator new, so that one new-expression counts once.
void* raw_malloc(std::size_t size) noexcept {
#if RINGGUARD_COUNT_MALLOC
  return __libc_malloc(size);
#else
  return std::malloc(size);
#endif
}
void* raw_aligned(std::size_t alignment, std::size_t size) noexcept {
#if RINGGUARD_COUNT_MALLOC
  return __libc_memalign(alignment, size);
#else
  return std::aligned_alloc(alignment, size);
#endif
}
}  // namespace

namespace {
void* counted_new(std::size_t size) {
  note_allocation();
  if (size == 0) size = 1;
  for (;;) {
    if (void* p = raw_malloc(size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
void* counted_new_aligned(std::size_t size, std::align_val_t al) {
  note_allocation();
  const auto alignment = static_cast<std::size_t>(al);
  if (size == 0) size = 1;
  size = (size + alignment - 1) / alignment * alignment;
  for (;;) {
    if (void* p = raw_aligned(alignment, size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}
}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return counted_new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) {
  return counted_new_aligned(size, al);
}
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  try {
    return counted_new_aligned(size, al);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  try {
    return counted_new_aligned(size, al);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace ringguard::test {

NoAllocationScope::NoAllocationScope(const char* what) noexcept : what_(what), start_(t_counted) {
  ++t_active_scopes;
}

NoAllocationScope::~NoAllocationScope() {
  const std::size_t n = t_counted - start_;
  --t_active_scopes;
  if (n != 0) {
    ADD_FAILURE() << "NoAllocationScope \"" << what_ << "\": " << n
                  << " heap allocation(s) inside a scope that must not allocate";
  }
}

std::size_t NoAllocationScope::allocations() const noexcept { return t_counted - start_; }

bool malloc_is_counted() noexcept { return RINGGUARD_COUNT_MALLOC != 0; }

std::size_t counted_allocations_on_this_thread() noexcept { return t_counted; }

}  // namespace ringguard::test
