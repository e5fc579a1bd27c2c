// The allocation guard must be able to fail: each allocation path below is one a
// real-time regression could take, and the guard has to see every one of them.
#include "lfr/testing/allocation_guard.hpp"

#include <gtest/gtest.h>

#include <malloc.h>
#include <array>
#include <atomic>
#include <cstdlib>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

using lfr::testing::AllocationGuard;

// Keeps the compiler from proving an allocation unused and removing it (allowed for new).
void escape(void* p) {
  asm volatile("" : : "g"(p) : "memory");
}

TEST(AllocationGuard, ReportsZeroWhenNothingAllocates) {
  AllocationGuard guard;
  int total = 0;
  for (int i = 0; i < 1000; ++i) {
    total += i;
  }
  escape(&total);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(guard.deallocations(), 0u);
  EXPECT_EQ(guard.bytes(), 0u);
}

TEST(AllocationGuard, CatchesOperatorNewAndDelete) {
  AllocationGuard guard;
  auto* p = new int(5);
  escape(p);
  delete p;
  EXPECT_EQ(guard.allocations(), 1u);
  EXPECT_EQ(guard.deallocations(), 1u);
  EXPECT_GE(guard.bytes(), sizeof(int));
}

TEST(AllocationGuard, CatchesArrayAndAlignedNew) {
  AllocationGuard guard;
  auto* a = new double[16];
  escape(a);
  delete[] a;
  struct alignas(128) Wide {
    char c[128];
  };
  auto* w = new Wide;
  escape(w);
  delete w;
  EXPECT_EQ(guard.allocations(), 2u);
  EXPECT_EQ(guard.deallocations(), 2u);
}

TEST(AllocationGuard, CatchesTheMallocFamily) {
  AllocationGuard guard;
  void* a = std::malloc(10);
  escape(a);
  void* b = std::calloc(4, 8);
  escape(b);
  a = std::realloc(a, 1000);
  escape(a);
  void* c = std::aligned_alloc(64, 128);
  escape(c);
  void* d = nullptr;
  ASSERT_EQ(posix_memalign(&d, 64, 64), 0);
  escape(d);
  void* e = memalign(32, 32);
  escape(e);
  EXPECT_EQ(guard.allocations(),
            6u);  // malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign
  for (void* p : {a, b, c, d, e}) {
    std::free(p);
  }
  EXPECT_GE(guard.deallocations(), 5u);
}

TEST(AllocationGuard, CatchesHiddenAllocationsInTheStandardLibrary) {
  std::vector<int> v;
  std::string s;
  AllocationGuard guard;
  v.push_back(1);      // first growth
  s.assign(100, 'x');  // beyond the small-string buffer
  std::function<void()> f = [big = std::array<char, 64>{}] {
    escape(const_cast<char*>(big.data()));
  };
  f();
  EXPECT_GE(guard.allocations(), 3u);
}

// The thread exists before the guard (creating one allocates), so the only allocation in
// the guarded scope is the worker's.
TEST(AllocationGuard, CatchesAllocationsOnOtherThreadsAndKeepsAPerThreadView) {
  std::atomic<bool> go{false};
  std::atomic<bool> done{false};
  std::thread t([&] {
    while (!go.load()) {
      std::this_thread::yield();
    }
    void* p = std::malloc(32);
    escape(p);
    std::free(p);
    done.store(true);
  });
  AllocationGuard guard;
  go.store(true);
  while (!done.load()) {
    std::this_thread::yield();
  }
  EXPECT_EQ(guard.this_thread_allocations(), 0u);
  EXPECT_GE(guard.allocations(), 1u);
  t.join();
}

TEST(AllocationGuard, NestedGuardsCountTheirOwnScopes) {
  AllocationGuard outer;
  auto first = std::make_unique<int>(1);
  escape(first.get());
  {
    AllocationGuard inner;
    auto second = std::make_unique<int>(2);
    escape(second.get());
    EXPECT_EQ(inner.allocations(), 1u);
  }
  EXPECT_EQ(outer.allocations(), 2u);
}

TEST(AllocationGuard, SaysWhichMechanismCounts) {
  const std::string mechanism = lfr::testing::allocation_counting_mechanism();
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  EXPECT_EQ(mechanism, "sanitizer hooks");
#else
  EXPECT_EQ(mechanism, "interposer");
#endif
}

}  // namespace
