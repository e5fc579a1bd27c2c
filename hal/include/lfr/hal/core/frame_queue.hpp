#pragma once
// Completed frames waiting for the consumer's timed pop(): a bounded queue with its capacity
// fixed at create() (a stream's buffer count, so it can never overflow), filled on the
// backend's thread and emptied on the consumer's. close() wakes a waiting consumer (stop).

#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "lfr/hal/core/camera.hpp"

namespace lfr::hal {

class FrameQueue {
 public:
  static expected<FrameQueue, Error> create(std::size_t capacity);

  // False when full (the caller holds more frames than it configured buffers for) or closed.
  bool push(const Frame& frame) noexcept;
  // The oldest frame; Error::timeout after `timeout`, wrong_state once closed and empty.
  expected<Frame, Error> pop(Duration timeout) noexcept;
  // The oldest frame if there is one, without waiting (for draining at stop()).
  expected<Frame, Error> try_pop() noexcept;
  void close() noexcept;
  void open() noexcept;
  [[nodiscard]] std::size_t size() const noexcept;

 private:
  struct Shared {
    std::mutex mutex;
    std::condition_variable ready;
    std::vector<Frame> ring;
    std::size_t head = 0;
    std::size_t count = 0;
    bool closed = false;
  };
  explicit FrameQueue(std::unique_ptr<Shared> shared) : shared_(std::move(shared)) {}
  static Frame take(Shared& s) noexcept;

  std::unique_ptr<Shared> shared_;  // mutex and condition variable: not movable themselves
};

}  // namespace lfr::hal
