#include "lfr/hal/sync/rgbz_assembler.hpp"

#include <algorithm>
#include <utility>

#include "lfr/platform/panic.hpp"

namespace lfr::hal {
namespace {

std::span<const float> as_floats(std::span<const std::byte> bytes) noexcept {
  // The cameras' pools hand out 64-byte aligned buffers, so the cast is to aligned floats.
  return {reinterpret_cast<const float*>(bytes.data()), bytes.size() / sizeof(float)};
}

}  // namespace

expected<std::unique_ptr<RgbzAssembler>, Error> RgbzAssembler::create(Camera& colour, Camera& depth,
                                                                      const RgbzConfig& config) {
  if (config.frames == 0 || config.ready == 0) {
    return unexpected(Error::invalid_configuration);
  }
  auto registration = DepthRegistration::create(config.depth, config.colour, config.extrinsics);
  if (!registration) {
    return unexpected(registration.error());
  }
  auto sync = FrameSync::create(config.sync);
  if (!sync) {
    return unexpected(sync.error());
  }
  auto pool = BufferPool::create(
      config.frames, std::size_t{config.colour.width} * config.colour.height * sizeof(float));
  if (!pool) {
    return unexpected(pool.error());
  }
  return std::unique_ptr<RgbzAssembler>(new RgbzAssembler(
      colour, depth, config, std::move(*sync), std::move(*registration), std::move(*pool)));
}

RgbzAssembler::RgbzAssembler(Camera& colour, Camera& depth, const RgbzConfig& config,
                             FrameSync sync, DepthRegistration registration, BufferPool pool)
    : colour_(colour),
      depth_(depth),
      config_(config),
      sync_(std::move(sync)),
      registration_(std::move(registration)),
      pool_(std::move(pool)) {
  ready_.resize(config.ready);
  stats_.sync = &sync_.stats();
}

RgbzAssembler::~RgbzAssembler() {
  // The cameras' callbacks point here: they must not outlive this object streaming.
  bool stopped_one = false;
  for (Camera* c : {&colour_, &depth_}) {
    if (c->state() == CameraState::streaming) {
      const bool stopped = c->stop().has_value();
      LFR_ASSERT(stopped, "a streaming camera stops");
      stopped_one = true;
    }
  }
  if (stopped_one) {
    drain();
  }
}

expected<void, Error> RgbzAssembler::configure(CameraConfig colour, CameraConfig depth) {
  if (colour.width != config_.colour.width || colour.height != config_.colour.height ||
      depth.width != config_.depth.width || depth.height != config_.depth.height) {
    return unexpected(Error::invalid_configuration);
  }
  if (depth.format != PixelFormat::depth_m32f) {
    return unexpected(Error::unsupported_format);
  }
  colour.on_frame = &RgbzAssembler::on_colour;
  colour.on_frame_context = this;
  depth.on_frame = &RgbzAssembler::on_depth;
  depth.on_frame_context = this;
  if (auto ok = depth_.configure(depth); !ok) {
    return ok;
  }
  if (auto ok = colour_.configure(colour); !ok) {
    return ok;
  }
  const std::lock_guard lock(mutex_);
  colour_frames_.assign(colour.buffers, Frame{});
  depth_frames_.assign(depth.buffers, Frame{});
  return {};
}

expected<void, Error> RgbzAssembler::start() {
  if (auto ok = depth_.start(); !ok) {
    return ok;
  }
  if (auto ok = colour_.start(); !ok) {
    const bool stopped = depth_.stop().has_value();
    LFR_ASSERT(stopped, "a camera started just now stops");
    return ok;
  }
  return {};
}

void RgbzAssembler::on_colour(void* self, const Frame& frame) {
  static_cast<RgbzAssembler*>(self)->arrived(SyncStream::colour, frame);
}

void RgbzAssembler::on_depth(void* self, const Frame& frame) {
  static_cast<RgbzAssembler*>(self)->arrived(SyncStream::depth, frame);
}

void RgbzAssembler::give_back(const SyncResult& r) noexcept {
  for (const SyncFrame& f : r.drops()) {
    Frame& held = frames_of(f.stream)[f.slot];
    hand_back(camera(f.stream), held);
    held = Frame{};
  }
}

void RgbzAssembler::hand_back(Camera& camera, const Frame& frame) noexcept {
  if (!camera.release_frame(frame)) {
    stats_.refused_releases.add();
  }
}

void RgbzAssembler::drop_ready_front(DropReason reason) noexcept {
  Pair& p = ready_[ready_head_];
  hand_back(colour_, p.colour);
  hand_back(depth_, p.depth);
  ready_head_ = (ready_head_ + 1) % ready_.size();
  --ready_count_;
  stats_.frames.drop(reason);
}

void RgbzAssembler::arrived(SyncStream stream, const Frame& frame) noexcept {
  {
    const std::lock_guard lock(mutex_);
    std::vector<Frame>& table = frames_of(stream);
    if (frame.slot >= table.size()) {
      // A slot beyond the buffers it was configured with: not a conforming camera. Handed back
      // unpaired; the accounting chain (camera completed != sync received) shows it.
      hand_back(camera(stream), frame);
      return;
    }
    table[frame.slot] = frame;
    const SyncResult r = sync_.push(stream, {frame.info, frame.slot});
    give_back(r);
    if (!r.paired) {
      return;
    }
    Pair pair{colour_frames_[r.pair.colour.slot], depth_frames_[r.pair.depth.slot]};
    colour_frames_[r.pair.colour.slot] = Frame{};
    depth_frames_[r.pair.depth.slot] = Frame{};
    if (ready_count_ == ready_.size()) {
      drop_ready_front(DropReason::pool_exhausted);  // the consumer is behind: keep the fresh
    }
    ready_[(ready_head_ + ready_count_) % ready_.size()] = pair;
    ++ready_count_;
  }
  arrived_cv_.notify_one();
}

expected<RgbzFrame, Error> RgbzAssembler::pop(Duration timeout) {
  if (pool_.available() == 0) {
    return unexpected(Error::pool_exhausted);
  }
  // The timeout runs on the pairing's clock (a simulated one in the HIL and in tests), the
  // waits between looks at it in real time.
  const Clock& clock = sync_.clock();
  const Timestamp deadline = clock.now() + timeout;
  // Wake at least twice per max_wait, to drop frames whose partner will not come.
  const Duration tick = std::max<Duration>(config_.sync.max_wait / 2, std::chrono::milliseconds(1));
  Pair pair;
  {
    std::unique_lock lock(mutex_);
    while (ready_count_ == 0) {
      give_back(sync_.expire());
      const Timestamp now = clock.now();
      if (now >= deadline) {
        return unexpected(Error::timeout);
      }
      arrived_cv_.wait_for(lock, std::min<Duration>(deadline - now, tick));
    }
    pair = ready_[ready_head_];
    ready_head_ = (ready_head_ + 1) % ready_.size();
    --ready_count_;
  }
  auto slot = pool_.acquire();
  if (!slot) {
    // Another thread took the last buffer since the check above.
    hand_back(colour_, pair.colour);
    hand_back(depth_, pair.depth);
    stats_.frames.drop(DropReason::pool_exhausted);
    return unexpected(Error::pool_exhausted);
  }
  const std::span<std::byte> bytes = pool_.buffer(*slot);
  const std::span<float> out{reinterpret_cast<float*>(bytes.data()), bytes.size() / sizeof(float)};
  auto registered = registration_.register_depth(as_floats(pair.depth.data), out);
  hand_back(depth_, pair.depth);  // its depth is in `out` now
  if (!registered) {
    // The depth camera delivered a frame of another size than configured.
    hand_back(colour_, pair.colour);
    const bool released = pool_.release(*slot).has_value();
    LFR_ASSERT(released, "a slot acquired just now goes back");
    stats_.frames.drop(DropReason::wrong_geometry);
    return unexpected(registered.error());
  }
  stats_.frames.complete();
  RgbzFrame f;
  f.colour = pair.colour;
  f.depth = pair.depth.info;
  f.depth_m = out;
  f.registration = *registered;
  f.slot = *slot;
  return f;
}

expected<void, Error> RgbzAssembler::release(const RgbzFrame& frame) {
  if (auto ok = pool_.release(frame.slot); !ok) {
    return ok;  // released twice, or never popped
  }
  return colour_.release_frame(frame.colour);
}

void RgbzAssembler::drain() noexcept {
  const std::lock_guard lock(mutex_);
  give_back(sync_.flush());
  while (ready_count_ > 0) {
    drop_ready_front(DropReason::stopped);
  }
}

expected<void, Error> RgbzAssembler::stop() {
  // Cameras first: once they are stopped no callback runs, and what waits here is final.
  const auto colour_stopped = colour_.stop();
  const auto depth_stopped = depth_.stop();
  drain();
  if (!colour_stopped) {
    return colour_stopped;
  }
  return depth_stopped;
}

}  // namespace lfr::hal
