#pragma once
// Counts heap allocations in a scope, for the runtime rule "no heap after start":
//
//   lfr::testing::AllocationGuard guard;
//   for (int i = 0; i < 1000; ++i) pipeline.process(frame);
//   EXPECT_EQ(guard.allocations(), 0u);
//
// Link the test executable with lfr::alloc_guard. It replaces operator new/delete and the
// malloc family (malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign, valloc,
// pvalloc, free) for the whole executable; under AddressSanitizer or ThreadSanitizer, which
// own the allocator, it counts through the sanitizer's allocation hooks instead. Counts cover
// every thread (real-time work runs on worker threads), with a per-thread view as well.

#include <cstdint>

namespace lfr::testing {

struct AllocationCounts {
  std::uint64_t allocations = 0;    // successful allocation calls (realloc counts as one)
  std::uint64_t deallocations = 0;  // free / delete of a non-null pointer
  std::uint64_t bytes = 0;          // bytes requested by the counted allocations
};

// Totals since the process started, all threads.
[[nodiscard]] AllocationCounts process_allocation_counts() noexcept;
// Totals since the calling thread started.
[[nodiscard]] AllocationCounts thread_allocation_counts() noexcept;
// Which mechanism counts: "interposer" or "sanitizer hooks".
[[nodiscard]] const char* allocation_counting_mechanism() noexcept;

class AllocationGuard {
 public:
  AllocationGuard() noexcept
      : process_start_(process_allocation_counts()), thread_start_(thread_allocation_counts()) {}

  // Since construction, on all threads.
  [[nodiscard]] std::uint64_t allocations() const noexcept {
    return process_allocation_counts().allocations - process_start_.allocations;
  }
  [[nodiscard]] std::uint64_t deallocations() const noexcept {
    return process_allocation_counts().deallocations - process_start_.deallocations;
  }
  [[nodiscard]] std::uint64_t bytes() const noexcept {
    return process_allocation_counts().bytes - process_start_.bytes;
  }
  // Since construction, on the constructing thread only (call from that thread).
  [[nodiscard]] std::uint64_t this_thread_allocations() const noexcept {
    return thread_allocation_counts().allocations - thread_start_.allocations;
  }

 private:
  AllocationCounts process_start_;
  AllocationCounts thread_start_;
};

}  // namespace lfr::testing
