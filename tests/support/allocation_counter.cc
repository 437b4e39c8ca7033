#include "tests/support/allocation_counter.h"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)

// Exported by the sanitizer runtime (libasan); GCC 12 ships no header that declares it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
void OnMalloc(const volatile void*, size_t) { Count(); }
void OnFree(const volatile void*) {}
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree);
}  // namespace

#else

// glibc's allocator under its exported internal names; the functions below interpose the public
// ones for the whole process (the executable's definitions win over libc's in symbol lookup).
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void* __libc_valloc(size_t size);
void* __libc_pvalloc(size_t size);
void __libc_free(void* p);

void* malloc(size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* memalign(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  Count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr && size != 0) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(size_t size) {
  Count();
  return __libc_valloc(size);
}
void* pvalloc(size_t size) {
  Count();
  return __libc_pvalloc(size);
}
void free(void* p) { __libc_free(p); }
}

#endif

namespace gw::testing {

void StartCountingAllocations() {
  g_allocations = 0;
  g_counting = true;
}

long StopCountingAllocations() {
  g_counting = false;
  return g_allocations.load();
}

long ProbeAllocations() {
  // Through volatile pointers, so the compiler can neither see nor elide the pairs.
  void* (*volatile allocate)(size_t) = std::malloc;
  void* (*volatile allocate_new)(size_t) = ::operator new;
  int (*volatile allocate_aligned)(void**, size_t, size_t) = posix_memalign;
  StartCountingAllocations();
  void* a = allocate(24);
  void* b = allocate_new(24);
  void* c = nullptr;
  const int aligned_failed = allocate_aligned(&c, 64, 24);
  const long seen = StopCountingAllocations();
  std::free(a);
  ::operator delete(b);
  if (aligned_failed == 0) std::free(c);
  return seen;
}

}  // namespace gw::testing
