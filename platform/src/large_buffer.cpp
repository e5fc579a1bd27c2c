#include "lfr/platform/large_buffer.hpp"

#include <sys/mman.h>

namespace lfr::detail {

void* map_large(std::size_t bytes) noexcept {
  void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) {
    return nullptr;
  }
#if defined(MADV_HUGEPAGE)
  // Advice only: where huge pages are off (or the range is too small) it changes nothing.
  static_cast<void>(::madvise(p, bytes, MADV_HUGEPAGE));
#endif
  return p;
}

void unmap_large(void* p, std::size_t bytes) noexcept {
  ::munmap(p, bytes);
}

}  // namespace lfr::detail
