// Micro-benchmarks of the real-time building blocks, each beside the ordinary heap/mutex
// way of doing the same job (the "peer"), timed in the same run.
//   build/release/bench/lfr_platform_bench --benchmark_repetitions=10
//       --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "lfr/platform/arena.hpp"
#include "lfr/platform/latency_histogram.hpp"
#include "lfr/platform/log.hpp"
#include "lfr/platform/object_pool.hpp"
#include "lfr/platform/spsc_queue.hpp"
#include "lfr/platform/steady_clock.hpp"

namespace {

struct Frame {
  std::uint64_t sequence = 0;
  std::uint8_t header[248] = {};
};

// The peer for the queue: what one writes without a lock-free queue at hand.
template <class T>
class MutexQueue {
 public:
  void push(T v) {
    std::lock_guard lock(mutex_);
    items_.push_back(v);
  }
  std::optional<T> pop() {
    std::lock_guard lock(mutex_);
    if (items_.empty()) {
      return std::nullopt;
    }
    T v = items_.front();
    items_.pop_front();
    return v;
  }

 private:
  std::mutex mutex_;
  std::deque<T> items_;
};

constexpr std::uint64_t kTransfer = 100'000;

// One producer thread hands kTransfer values to this thread through `q`.
template <class Queue, class Push, class Pop>
void transfer_between_threads(benchmark::State& state, Push push, Pop pop) {
  for (auto _ : state) {
    auto q = std::make_unique<Queue>();
    std::thread producer([&] {
      for (std::uint64_t i = 0; i < kTransfer;) {
        if (push(*q, i)) {
          ++i;
        }
      }
    });
    std::uint64_t sum = 0;
    for (std::uint64_t n = 0; n < kTransfer;) {
      if (auto v = pop(*q)) {
        sum += *v;
        ++n;
      }
    }
    producer.join();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kTransfer));
}

void BM_SpscQueue_TwoThreads(benchmark::State& state) {
  using Queue = lfr::SpscQueue<std::uint64_t, 1024>;
  transfer_between_threads<Queue>(
      state, [](Queue& q, std::uint64_t v) { return q.try_push(v).has_value(); },
      [](Queue& q) { return q.try_pop(); });
}
BENCHMARK(BM_SpscQueue_TwoThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_MutexDeque_TwoThreads(benchmark::State& state) {
  using Queue = MutexQueue<std::uint64_t>;
  transfer_between_threads<Queue>(
      state,
      [](Queue& q, std::uint64_t v) {
        q.push(v);
        return true;
      },
      [](Queue& q) { return q.pop(); });
}
BENCHMARK(BM_MutexDeque_TwoThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_ObjectPool_AcquireRelease(benchmark::State& state) {
  auto pool = std::make_unique<lfr::ObjectPool<Frame, 64>>();
  std::uint64_t i = 0;
  for (auto _ : state) {
    Frame* f = pool->acquire().value();
    f->sequence = i++;
    benchmark::DoNotOptimize(f);
    if (!pool->release(f)) {
      state.SkipWithError("ObjectPool::release failed");
      break;
    }
  }
}
BENCHMARK(BM_ObjectPool_AcquireRelease);

void BM_HeapNewDelete(benchmark::State& state) {
  std::uint64_t i = 0;
  for (auto _ : state) {
    auto f = std::make_unique<Frame>();
    f->sequence = i++;
    benchmark::DoNotOptimize(f.get());
  }
}
BENCHMARK(BM_HeapNewDelete);

void BM_Arena_FrameScratch(benchmark::State& state) {
  auto arena = lfr::Arena::create(1 << 20).value();
  const auto start = arena.mark();
  for (auto _ : state) {
    for (int k = 0; k < 8; ++k) {
      void* p = arena.allocate(4096, 64).value();
      benchmark::DoNotOptimize(p);
    }
    if (!arena.rewind(start)) {
      state.SkipWithError("Arena::rewind failed");
      break;
    }
  }
}
BENCHMARK(BM_Arena_FrameScratch);

void BM_Malloc_FrameScratch(benchmark::State& state) {
  for (auto _ : state) {
    void* blocks[8];
    for (auto& b : blocks) {
      b = ::operator new (4096, std::align_val_t{64});
      benchmark::DoNotOptimize(b);
    }
    for (auto* b : blocks) {
      ::operator delete (b, std::align_val_t{64});
    }
  }
}
BENCHMARK(BM_Malloc_FrameScratch);

void BM_LatencyHistogram_Record(benchmark::State& state) {
  lfr::LatencyHistogram h;
  std::int64_t ns = 1;
  for (auto _ : state) {
    h.record(lfr::Duration(ns));
    ns = (ns * 1103515245 + 12345) & 0x3FFFFFFF;  // spread over many buckets
  }
  benchmark::DoNotOptimize(h.count());
}
BENCHMARK(BM_LatencyHistogram_Record);

void BM_Log_WriteFormatted(benchmark::State& state) {
  lfr::SteadyClock clock;
  auto log = lfr::Log::create(clock, 1024).value();
  lfr::LogRecord r;
  int i = 0;
  for (auto _ : state) {
    // A full log drops the record (and counts it) by design; what is timed is the write.
    benchmark::DoNotOptimize(log.write(lfr::LogLevel::info, "frame %d: %d keypoints", i, i * 3));
    if (++i % 512 == 0) {
      state.PauseTiming();
      while (log.take(r)) {
      }
      state.ResumeTiming();
    }
  }
}
BENCHMARK(BM_Log_WriteFormatted);

}  // namespace

BENCHMARK_MAIN();
