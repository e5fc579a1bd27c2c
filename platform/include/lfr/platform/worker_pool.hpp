#pragma once
// A fixed set of worker threads that, together with the calling thread, run one batch of
// indexed tasks at a time: `run(count, body)` calls body(index, lane) for every index in
// [0, count) and returns when all have finished. The threads start at create() and wait on a
// condition variable between batches, so a batch allocates nothing and costs one wake-up.
//
// Tasks are handed out through one atomic counter (the first free lane takes the next index),
// so uneven tasks balance themselves. `lane` names the thread running a task, 0 being the
// caller; a lane runs one task at a time, so scratch memory kept per lane needs no locks.
// Results must not depend on which lane runs which task: that is how callers keep threaded
// and single-threaded runs identical.
//
// One batch at a time: calls of run() from several threads take turns (a batch runs to its
// end before the next starts); run() is never called from inside a task.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string_view>
#include <thread>
#include <vector>

#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

class WorkerPool {
 public:
  using Task = void (*)(void* context, std::size_t index, std::size_t lane) noexcept;

  static constexpr std::size_t kMaxLanes = 64;

  // `lanes` threads in all, the caller included (so lanes - 1 are started, and have started
  // when it returns); 1 starts none and runs every task on the caller. Worker threads are named
  // "<name>-<lane>" (at most 15 characters in all, as Linux allows). Fails with invalid_argument
  // for 0 or more than kMaxLanes lanes, system_error when a thread cannot be started.
  static expected<std::unique_ptr<WorkerPool>, Error> create(std::size_t lanes,
                                                             std::string_view name = "lfr-worker");

  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  ~WorkerPool();

  [[nodiscard]] std::size_t lanes() const noexcept { return workers_.size() + 1; }

  // Runs task(context, i, lane) for i in [0, count); returns when every call has returned.
  void run(Task task, void* context, std::size_t count) noexcept;

  // The same for a callable `body(index, lane)`, which must not throw.
  template <typename Body>
  void run(std::size_t count, Body& body) noexcept {
    run([](void* c, std::size_t i,
           std::size_t lane) noexcept { (*static_cast<Body*>(c))(i, lane); },
        &body, count);
  }

 private:
  WorkerPool() = default;
  void work(std::size_t lane) noexcept;
  void drain(std::size_t lane) noexcept;

  std::vector<std::thread> workers_;
  std::mutex batch_;  // held by the run() whose batch is running
  std::mutex mutex_;
  std::condition_variable wake_;   // a new batch, or stop
  std::condition_variable done_;   // every worker finished the batch
  std::condition_variable ready_;  // a worker started
  std::size_t started_ = 0;        // workers started; guarded by mutex_
  std::uint64_t generation_ = 0;   // batches started; guarded by mutex_
  std::size_t finished_ = 0;       // workers done with the current batch; guarded by mutex_
  bool stop_ = false;              // guarded by mutex_
  // The current batch: written under mutex_ before generation_ moves on, read by workers
  // after they saw it move, so the lock orders both.
  Task task_ = nullptr;
  void* context_ = nullptr;
  std::size_t count_ = 0;
  std::atomic<std::size_t> next_{0};  // the next index to hand out
};

}  // namespace lfr
