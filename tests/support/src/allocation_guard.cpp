// The allocation counter behind AllocationGuard. Two mechanisms, chosen at compile time:
//
// - Plain builds replace the allocator entry points. Defining malloc & co. in the
//   executable is glibc's documented way to replace malloc; each replacement counts and
//   forwards to glibc's own implementation (__libc_malloc & co.), so memory obtained
//   anywhere (libc, libstdc++, ld.so) can be freed anywhere.
// - Under ASan/TSan the sanitizer already owns malloc; replacing it would bypass its
//   checks, so the sanitizer's allocation hooks count instead (they see every allocation,
//   operator new included).
#include "lfr/testing/allocation_guard.hpp"

#include <malloc.h>  // declares memalign, pvalloc, valloc, which are replaced below
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LFR_ALLOC_GUARD_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LFR_ALLOC_GUARD_HOOKS 1
#endif
#endif

#if defined(LFR_ALLOC_GUARD_HOOKS)
// From the sanitizers' allocator_interface.h, which GCC does not install; the runtimes of
// ASan and TSan (libasan, libtsan) export it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace lfr::testing {
namespace {

std::atomic<std::uint64_t> g_allocations{0};
std::atomic<std::uint64_t> g_deallocations{0};
std::atomic<std::uint64_t> g_bytes{0};
// Plain integers in static TLS: reading them can never allocate (no dynamic TLS, no guard).
thread_local std::uint64_t t_allocations = 0;
thread_local std::uint64_t t_deallocations = 0;
thread_local std::uint64_t t_bytes = 0;

void count_allocation(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(size, std::memory_order_relaxed);
  ++t_allocations;
  t_bytes += size;
}

void count_deallocation() noexcept {
  g_deallocations.fetch_add(1, std::memory_order_relaxed);
  ++t_deallocations;
}

}  // namespace

AllocationCounts process_allocation_counts() noexcept {
  return {g_allocations.load(std::memory_order_relaxed),
          g_deallocations.load(std::memory_order_relaxed), g_bytes.load(std::memory_order_relaxed)};
}

AllocationCounts thread_allocation_counts() noexcept {
  return {t_allocations, t_deallocations, t_bytes};
}

}  // namespace lfr::testing

#if defined(LFR_ALLOC_GUARD_HOOKS)

namespace lfr::testing {

const char* allocation_counting_mechanism() noexcept {
  return "sanitizer hooks";
}

namespace {
void on_malloc(const volatile void* /*ptr*/, std::size_t size) {
  count_allocation(size);
}
void on_free(const volatile void* ptr) {
  if (ptr != nullptr) {
    count_deallocation();
  }
}
// Installed before main() so that a guard in any test sees every allocation.
[[maybe_unused]] const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&on_malloc, &on_free);
}  // namespace

}  // namespace lfr::testing

#if defined(__SANITIZE_THREAD__)
// GCC 12's ThreadSanitizer runs no allocation hooks for the aligned C allocators, so those
// three are wrapped here: count, then forward to the sanitizer's own interceptor.
extern "C" {
void* __interceptor_aligned_alloc(std::size_t alignment, std::size_t size);
int __interceptor_posix_memalign(void** out, std::size_t alignment, std::size_t size);
void* __interceptor_memalign(std::size_t alignment, std::size_t size);

void* aligned_alloc(std::size_t alignment, std::size_t size) {
  void* p = __interceptor_aligned_alloc(alignment, size);
  if (p != nullptr) {
    lfr::testing::count_allocation(size);
  }
  return p;
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  const int rc = __interceptor_posix_memalign(out, alignment, size);
  if (rc == 0) {
    lfr::testing::count_allocation(size);
  }
  return rc;
}
void* memalign(std::size_t alignment, std::size_t size) {
  void* p = __interceptor_memalign(alignment, size);
  if (p != nullptr) {
    lfr::testing::count_allocation(size);
  }
  return p;
}
}  // extern "C"
#endif

#else  // replacement allocator

const char* lfr::testing::allocation_counting_mechanism() noexcept {
  return "interposer";
}

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* __libc_valloc(std::size_t size);
void* __libc_pvalloc(std::size_t size);
void __libc_free(void* ptr);
}

namespace {
using lfr::testing::count_allocation;
using lfr::testing::count_deallocation;

void* counted(void* p, std::size_t size) noexcept {
  if (p != nullptr) {
    count_allocation(size);
  }
  return p;
}

bool valid_alignment(std::size_t alignment) noexcept {
  return alignment != 0 && (alignment & (alignment - 1)) == 0;
}

void* aligned_or_plain(std::size_t alignment, std::size_t size) noexcept {
  return alignment <= alignof(std::max_align_t) ? __libc_malloc(size)
                                                : __libc_memalign(alignment, size);
}

void* new_impl(std::size_t size, std::size_t alignment) {
  if (size == 0) {
    size = 1;
  }
  for (;;) {
    if (void* p = aligned_or_plain(alignment, size)) {
      count_allocation(size);
      return p;
    }
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) {
      throw std::bad_alloc();
    }
    handler();
  }
}

void* new_nothrow(std::size_t size, std::size_t alignment) noexcept {
  try {
    return new_impl(size, alignment);
  } catch (...) {
    return nullptr;
  }
}

void delete_impl(void* p) noexcept {
  if (p != nullptr) {
    count_deallocation();
    __libc_free(p);
  }
}

constexpr std::size_t kDefaultNewAlignment = __STDCPP_DEFAULT_NEW_ALIGNMENT__;
}  // namespace

// NOLINTBEGIN(cppcoreguidelines-no-malloc): this file is the allocator.
extern "C" {

void* malloc(std::size_t size) {
  return counted(__libc_malloc(size), size);
}

void* calloc(std::size_t n, std::size_t size) {
  return counted(__libc_calloc(n, size), n * size);
}

void* realloc(void* ptr, std::size_t size) {
  void* p = __libc_realloc(ptr, size);
  if (ptr != nullptr && size == 0) {
    count_deallocation();  // realloc(p, 0) frees p
    return p;
  }
  if (p != nullptr) {
    if (ptr != nullptr) {
      count_deallocation();
    }
    count_allocation(size);
  }
  return p;
}

void free(void* ptr) {
  if (ptr != nullptr) {
    count_deallocation();
  }
  __libc_free(ptr);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) {
  if (!valid_alignment(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return counted(__libc_memalign(alignment, size), size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  if (!valid_alignment(alignment) || alignment % sizeof(void*) != 0) {
    return EINVAL;
  }
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) {
    return ENOMEM;
  }
  *out = counted(p, size);
  return 0;
}

void* memalign(std::size_t alignment, std::size_t size) {
  return counted(__libc_memalign(alignment, size), size);
}

void* valloc(std::size_t size) {
  return counted(__libc_valloc(size), size);
}

void* pvalloc(std::size_t size) {
  return counted(__libc_pvalloc(size), size);
}

}  // extern "C"
// NOLINTEND(cppcoreguidelines-no-malloc)

void* operator new(std::size_t size) {
  return new_impl(size, kDefaultNewAlignment);
}
void* operator new[](std::size_t size) {
  return new_impl(size, kDefaultNewAlignment);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return new_nothrow(size, kDefaultNewAlignment);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return new_nothrow(size, kDefaultNewAlignment);
}
void* operator new(std::size_t size, std::align_val_t al) {
  return new_impl(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al) {
  return new_impl(size, static_cast<std::size_t>(al));
}
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return new_nothrow(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  return new_nothrow(size, static_cast<std::size_t>(al));
}

void operator delete(void* p) noexcept {
  delete_impl(p);
}
void operator delete[](void* p) noexcept {
  delete_impl(p);
}
void operator delete(void* p, std::size_t) noexcept {
  delete_impl(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  delete_impl(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  delete_impl(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  delete_impl(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  delete_impl(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  delete_impl(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  delete_impl(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  delete_impl(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  delete_impl(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  delete_impl(p);
}

#endif
