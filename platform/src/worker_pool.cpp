#include "lfr/platform/worker_pool.hpp"

#include <string>
#include <system_error>

#include "lfr/platform/thread_setup.hpp"

namespace lfr {

expected<std::unique_ptr<WorkerPool>, Error> WorkerPool::create(std::size_t lanes,
                                                                std::string_view name) {
  if (lanes == 0 || lanes > kMaxLanes) {
    return unexpected(Error::invalid_argument);
  }
  std::unique_ptr<WorkerPool> pool(new WorkerPool());
  pool->workers_.reserve(lanes - 1);
  for (std::size_t lane = 1; lane < lanes; ++lane) {
    std::string thread_name(name.substr(0, 11));
    thread_name += '-';
    thread_name += std::to_string(lane);
    try {
      pool->workers_.emplace_back([p = pool.get(), lane, thread_name] {
        ThreadConfig config;
        config.name = thread_name;
        // Only a name: it helps ps and top, and a refusal changes nothing else.
        setup_current_thread(config);
        p->work(lane);
      });
    } catch (const std::system_error&) {
      return unexpected(Error::system_error);  // the destructor joins those started
    }
  }
  // Every worker started and waiting before the pool is handed out: a thread's start (the
  // runtime's first allocations for it among others) belongs to init, not to the first batch,
  // which on a loaded machine might otherwise still overlap it.
  std::unique_lock lock(pool->mutex_);
  pool->ready_.wait(lock, [&] { return pool->started_ == pool->workers_.size(); });
  lock.unlock();
  return pool;
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) {
    t.join();
  }
}

void WorkerPool::drain(std::size_t lane) noexcept {
  for (;;) {
    const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
    if (i >= count_) {
      return;
    }
    task_(context_, i, lane);
  }
}

void WorkerPool::work(std::size_t lane) noexcept {
  std::uint64_t seen = 0;
  {
    const std::lock_guard lock(mutex_);
    ++started_;
  }
  ready_.notify_one();
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) {
        return;
      }
      seen = generation_;
    }
    drain(lane);
    bool last = false;
    {
      const std::lock_guard lock(mutex_);
      last = ++finished_ == workers_.size();
    }
    if (last) {
      done_.notify_one();
    }
  }
}

void WorkerPool::run(Task task, void* context, std::size_t count) noexcept {
  if (workers_.empty() || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) {
      task(context, i, 0);
    }
    return;
  }
  const std::lock_guard batch(batch_);
  {
    const std::lock_guard lock(mutex_);
    task_ = task;
    context_ = context;
    count_ = count;
    next_.store(0, std::memory_order_relaxed);
    finished_ = 0;
    ++generation_;
  }
  wake_.notify_all();
  drain(0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return finished_ == workers_.size(); });
}

}  // namespace lfr
