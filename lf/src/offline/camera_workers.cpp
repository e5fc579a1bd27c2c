#include "offline/camera_workers.hpp"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace lfr::lf::detail {

void for_each_camera(std::uint32_t cameras, unsigned threads,
                     const std::function<void(std::uint32_t cam)>& body,
                     const CameraProgress& progress) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned n = std::max(1u, std::min(threads == 0 ? hw : threads, cameras));
  std::mutex mutex;
  std::condition_variable finished;
  std::uint32_t next = 0;  // guarded by mutex
  std::uint32_t done = 0;  // guarded by mutex
  auto worker = [&] {
    std::unique_lock lock(mutex);
    while (next < cameras) {
      const std::uint32_t cam = next++;
      lock.unlock();
      body(cam);
      lock.lock();
      ++done;
      finished.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < n; ++t) {
    pool.emplace_back(worker);
  }
  // Woken by each camera that finishes, not by a clock: one report per change seen.
  std::uint32_t reported = 0;
  {
    std::unique_lock lock(mutex);
    while (reported < cameras) {
      finished.wait(lock, [&] { return done != reported; });
      reported = done;
      if (progress) {
        lock.unlock();
        progress(reported, cameras);
        lock.lock();
      }
    }
  }
  for (auto& t : pool) {
    t.join();
  }
}

}  // namespace lfr::lf::detail
