#include "lfr/hal/core/frame_queue.hpp"

namespace lfr::hal {

expected<FrameQueue, Error> FrameQueue::create(std::size_t capacity) {
  if (capacity == 0) {
    return unexpected(Error::invalid_configuration);
  }
  auto shared = std::make_unique<Shared>();
  shared->ring.resize(capacity);
  return FrameQueue(std::move(shared));
}

bool FrameQueue::push(const Frame& frame) noexcept {
  Shared& s = *shared_;
  {
    const std::lock_guard lock(s.mutex);
    if (s.closed || s.count == s.ring.size()) {
      return false;
    }
    s.ring[(s.head + s.count) % s.ring.size()] = frame;
    ++s.count;
  }
  s.ready.notify_one();
  return true;
}

Frame FrameQueue::take(Shared& s) noexcept {
  const Frame f = s.ring[s.head];
  s.head = (s.head + 1) % s.ring.size();
  --s.count;
  return f;
}

expected<Frame, Error> FrameQueue::pop(Duration timeout) noexcept {
  Shared& s = *shared_;
  std::unique_lock lock(s.mutex);
  if (!s.ready.wait_for(lock, timeout, [&s] { return s.count > 0 || s.closed; })) {
    return unexpected(Error::timeout);
  }
  if (s.count == 0) {
    return unexpected(Error::wrong_state);
  }
  return take(s);
}

expected<Frame, Error> FrameQueue::try_pop() noexcept {
  Shared& s = *shared_;
  const std::lock_guard lock(s.mutex);
  if (s.count == 0) {
    return unexpected(Error::timeout);
  }
  return take(s);
}

void FrameQueue::close() noexcept {
  {
    const std::lock_guard lock(shared_->mutex);
    shared_->closed = true;
  }
  shared_->ready.notify_all();
}

void FrameQueue::open() noexcept {
  const std::lock_guard lock(shared_->mutex);
  shared_->closed = false;
}

std::size_t FrameQueue::size() const noexcept {
  const std::lock_guard lock(shared_->mutex);
  return shared_->count;
}

}  // namespace lfr::hal
