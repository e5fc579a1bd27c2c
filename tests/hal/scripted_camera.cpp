#include "scripted_camera.hpp"

#include "lfr/hal/core/camera_state.hpp"
#include "lfr/platform/panic.hpp"
#include "lfr/platform/steady_clock.hpp"

namespace lfr::testing {

using hal::CameraCall;
using hal::CameraState;
using hal::Error;

namespace {
const SteadyClock kClock;
}  // namespace

ScriptedCamera::~ScriptedCamera() {
  if (thread_.joinable()) {
    running_.store(false);
    thread_.join();
  }
}

expected<void, Error> ScriptedCamera::advance(CameraCall call) {
  const std::lock_guard lock(state_mutex_);
  auto next = hal::transition(state_, call);
  if (!next) {
    return unexpected(next.error());
  }
  state_ = *next;
  return {};
}

CameraState ScriptedCamera::state() const noexcept {
  const std::lock_guard lock(state_mutex_);
  return state_;
}

expected<void, Error> ScriptedCamera::acquire() {
  return advance(CameraCall::acquire);
}

expected<void, Error> ScriptedCamera::configure(const hal::CameraConfig& config) {
  {
    const std::lock_guard lock(state_mutex_);
    if (auto next = hal::transition(state_, CameraCall::configure); !next) {
      return unexpected(next.error());
    }
  }
  auto pool = hal::BufferPool::create(config.buffers, std::size_t{config.width} * config.height *
                                                          hal::bytes_per_pixel(config.format));
  if (!pool) {
    return unexpected(pool.error());
  }
  auto queue = hal::FrameQueue::create(config.buffers);
  if (!queue) {
    return unexpected(queue.error());
  }
  pool_.emplace(std::move(*pool));
  queue_.emplace(std::move(*queue));
  config_ = config;
  return advance(CameraCall::configure);
}

expected<void, Error> ScriptedCamera::start() {
  if (auto ok = advance(CameraCall::start); !ok) {
    return ok;
  }
  queue_->open();
  finished_.store(false);
  running_.store(true);
  thread_ = std::thread([this] { run(); });
  return {};
}

void ScriptedCamera::run() noexcept {
  auto next = std::chrono::steady_clock::now();
  for (std::uint32_t n = 0; n < options_.frames && running_.load(); ++n) {
    std::this_thread::sleep_until(next);
    next += options_.period;
    if (options_.lose_every != 0 && n % options_.lose_every == options_.lose_every - 1) {
      stats_.frames.drop(hal::DropReason::sequence_gap);
      continue;
    }
    auto slot = pool_->acquire();
    if (!slot) {
      stats_.frames.drop(hal::DropReason::pool_exhausted);
      continue;
    }
    hal::Frame f;
    f.slot = *slot;
    f.data = pool_->buffer(*slot).first(pool_->bytes());
    if (options_.fill != nullptr) {
      options_.fill(n, pool_->buffer(*slot).first(pool_->bytes()));
    }
    f.info.sensor_id = options_.sensor_id;
    f.info.sequence = n;
    f.info.trigger_id = options_.triggered ? n + 1 : 0;
    f.info.device_time_ns = static_cast<std::uint64_t>(
        std::chrono::duration_cast<std::chrono::nanoseconds>(options_.period).count() * n +
        options_.device_time_offset_ns);
    f.info.host_time = kClock.now();
    f.info.format = config_.format;
    f.info.width = config_.width;
    f.info.height = config_.height;
    f.info.stride = std::size_t{config_.width} * hal::bytes_per_pixel(config_.format);
    stats_.frames.complete();
    if (config_.on_frame != nullptr) {
      config_.on_frame(config_.on_frame_context, f);
    } else {
      const bool queued = queue_->push(f);
      LFR_ASSERT(queued, "the queue has a place for every pool buffer");
    }
  }
  finished_.store(true);
}

expected<hal::Frame, Error> ScriptedCamera::pop(Duration timeout) {
  if (auto ok = advance(CameraCall::pop); !ok) {
    return unexpected(ok.error());
  }
  if (config_.on_frame != nullptr) {
    return unexpected(Error::wrong_state);
  }
  return queue_->pop(timeout);
}

expected<void, Error> ScriptedCamera::release_frame(const hal::Frame& frame) {
  if (auto ok = advance(CameraCall::release_frame); !ok) {
    return ok;
  }
  const std::uint32_t n = releases_.fetch_add(1) + 1;
  if (options_.refuse_release_every != 0 && n % options_.refuse_release_every == 0) {
    return unexpected(Error::wrong_state);
  }
  return pool_->release(frame.slot);
}

expected<void, Error> ScriptedCamera::stop() {
  if (auto ok = advance(CameraCall::stop); !ok) {
    return ok;
  }
  running_.store(false);
  thread_.join();
  queue_->close();
  while (auto f = queue_->try_pop()) {
    // Delivered, never taken: the consumer's loss; its buffer goes back.
    const bool released = pool_->release(f->slot).has_value();
    LFR_ASSERT(released, "a queued frame's buffer is in use");
  }
  return {};
}

expected<void, Error> ScriptedCamera::release() {
  return advance(CameraCall::release);
}

}  // namespace lfr::testing
