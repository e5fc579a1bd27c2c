#include "lfr/hal/tof/usb_tof_camera.hpp"

#include <libusb.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/streaming_camera.hpp"
#include "lfr/hal/core/camera_state.hpp"
#include "lfr/hal/core/frame_queue.hpp"
#include "lfr/hal/tof/tof_frame.hpp"
#include "lfr/hal/tof/tof_stream.hpp"
#include "lfr/platform/panic.hpp"
#include "lfr/platform/steady_clock.hpp"

namespace lfr::hal {
namespace {

constexpr int kEventMicroseconds = 10'000;  // the event thread's turn: transfers, reconnect

}  // namespace

struct UsbTofCamera::Impl : detail::StreamingCamera {
  UsbTofOptions options;

  libusb_context* context = nullptr;
  libusb_device_handle* handle = nullptr;  // null while the device is gone
  std::optional<TofStream> stream;
  std::vector<libusb_transfer*> transfers;
  std::vector<std::vector<std::uint8_t>> transfer_buffers;
  std::vector<DepthFrame> delivered;  // per pool slot: the frame handed out from it
  std::mutex release_mutex;           // the consumer's releases against the event thread

  std::atomic<bool> running{false};
  std::size_t in_flight = 0;  // event thread only (and stop(), after it joined)
  bool lost = false;
  std::thread events;

  ~Impl() {
    if (events.joinable()) {
      running.store(false);
      events.join();
    }
    for (libusb_transfer* t : transfers) {
      libusb_free_transfer(t);
    }
    close();
    if (context != nullptr) {
      libusb_exit(context);
    }
  }

  void close() noexcept {
    if (handle != nullptr) {
      libusb_release_interface(handle, options.interface_number);
      libusb_close(handle);
      handle = nullptr;
    }
  }

  expected<void, Error> open() noexcept {
    libusb_device_handle* h =
        libusb_open_device_with_vid_pid(context, options.vendor_id, options.product_id);
    if (h == nullptr) {
      return unexpected(Error::device_not_found);
    }
    const int claimed = libusb_claim_interface(h, options.interface_number);
    if (claimed != 0) {
      libusb_close(h);
      return unexpected(claimed == LIBUSB_ERROR_NO_DEVICE ? Error::device_lost : Error::io_error);
    }
    handle = h;
    return {};
  }

  static void LIBUSB_CALL on_transfer(libusb_transfer* t) {
    static_cast<Impl*>(t->user_data)->completed(t);
  }

  [[nodiscard]] bool submit(libusb_transfer* t) noexcept {
    t->dev_handle = handle;
    if (handle == nullptr || libusb_submit_transfer(t) != 0) {
      return false;
    }
    ++in_flight;
    return true;
  }

  void deliver(const DepthFrame& f) noexcept {
    Frame frame;
    frame.info = f.info;
    frame.slot = f.slot;
    frame.data = std::as_bytes(f.depth_m);
    {
      const std::lock_guard lock(release_mutex);
      delivered[f.slot] = f;
    }
    if (config.on_frame != nullptr) {
      config.on_frame(config.on_frame_context, frame);
    } else {
      const bool queued = queue->push(frame);
      LFR_ASSERT(queued, "the frame queue has as many places as the pool has buffers");
    }
  }

  // On the event thread, inside libusb_handle_events.
  void completed(libusb_transfer* t) noexcept {
    --in_flight;
    switch (t->status) {
      case LIBUSB_TRANSFER_COMPLETED: {
        const auto f = stream->on_transfer({t->buffer, static_cast<std::size_t>(t->actual_length)},
                                           clock->now());
        if (f) {
          deliver(*f);
        }
        break;
      }
      case LIBUSB_TRANSFER_TIMED_OUT:  // nothing sent in time (triggered, or idle): no frame
        break;
      case LIBUSB_TRANSFER_NO_DEVICE:
        lost = true;
        return;  // not resubmitted: the device is gone
      case LIBUSB_TRANSFER_CANCELLED:
        return;  // stopping
      case LIBUSB_TRANSFER_ERROR:
      case LIBUSB_TRANSFER_STALL:
      case LIBUSB_TRANSFER_OVERFLOW:
        stream->on_transfer_failed();  // a frame was on its way and is lost
        break;
    }
    if (running.load() && !lost && !submit(t)) {
      lost = true;
    }
  }

  void reconnect() {
    close();
    if (!detail::retry_with_backoff(running, options.reconnect_backoff_min,
                                    options.reconnect_backoff_max, [this] { return open(); })) {
      return;
    }
    stream->restart();
    lost = false;
    for (libusb_transfer* t : transfers) {
      if (!submit(t)) {
        lost = true;  // gone again: the event loop reconnects once the rest are back
      }
    }
    stats.reconnects.add();
  }

  void event_loop() {
    while (running.load()) {
      timeval tv{0, kEventMicroseconds};
      libusb_handle_events_timeout_completed(context, &tv, nullptr);
      if (lost && in_flight == 0) {
        reconnect();
      }
    }
  }
};

expected<std::unique_ptr<UsbTofCamera>, Error> UsbTofCamera::create(const UsbTofOptions& options) {
  if (options.transfers == 0 || options.decoder.width == 0 || options.decoder.height == 0 ||
      !detail::valid_backoff(options.reconnect_backoff_min, options.reconnect_backoff_max)) {
    return unexpected(Error::invalid_configuration);
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->use_clock(options.clock);
  return std::unique_ptr<UsbTofCamera>(new UsbTofCamera(std::move(impl)));
}

UsbTofCamera::UsbTofCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

UsbTofCamera::~UsbTofCamera() {
  if (impl_->state.load() == CameraState::streaming) {
    const bool stopped = stop().has_value();
    LFR_ASSERT(stopped, "a streaming camera stops");
  }
}

expected<void, Error> UsbTofCamera::acquire() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::acquire); !ok) {
    return ok;
  }
  if (s.context == nullptr && libusb_init(&s.context) != 0) {
    s.context = nullptr;
    return unexpected(Error::io_error);
  }
  if (auto opened = s.open(); !opened) {
    return opened;
  }
  s.state = CameraState::acquired;
  return {};
}

expected<void, Error> UsbTofCamera::configure(const CameraConfig& config) {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::configure); !ok) {
    return ok;
  }
  if (config.format != PixelFormat::depth_m32f) {
    return unexpected(Error::unsupported_format);
  }
  if (config.width != s.options.decoder.width || config.height != s.options.decoder.height ||
      config.buffers == 0) {
    return unexpected(Error::invalid_configuration);  // the sensor's size is fixed
  }
  TofStreamConfig sc;
  sc.decoder = s.options.decoder;
  sc.buffers = config.buffers;
  sc.sensor_id = config.sensor_id;
  sc.stats = &s.stats.frames;
  auto stream = TofStream::create(sc);
  auto queue = FrameQueue::create(config.buffers);
  if (!stream || !queue) {
    return unexpected(Error::invalid_configuration);
  }
  s.config = config;
  s.stream.emplace(std::move(*stream));
  s.queue.emplace(std::move(*queue));
  s.delivered.assign(config.buffers, DepthFrame{});
  const std::size_t bytes = tof_frame_bytes(s.options.decoder.width, s.options.decoder.height);
  if (s.transfers.empty()) {
    for (std::size_t i = 0; i < s.options.transfers; ++i) {
      libusb_transfer* t = libusb_alloc_transfer(0);
      if (t == nullptr) {
        return unexpected(Error::io_error);
      }
      s.transfers.push_back(t);
    }
  }
  s.transfer_buffers.assign(s.options.transfers, std::vector<std::uint8_t>(bytes));
  for (std::size_t i = 0; i < s.transfers.size(); ++i) {
    libusb_fill_bulk_transfer(s.transfers[i], s.handle, s.options.endpoint,
                              s.transfer_buffers[i].data(), static_cast<int>(bytes),
                              &Impl::on_transfer, &s,
                              static_cast<unsigned>(s.options.transfer_timeout.count()));
  }
  s.state = CameraState::configured;
  return {};
}

expected<void, Error> UsbTofCamera::start() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::start); !ok) {
    return ok;
  }
  if (s.handle == nullptr) {
    return unexpected(Error::device_lost);
  }
  s.queue->open();
  s.lost = false;
  s.running.store(true);
  for (libusb_transfer* t : s.transfers) {
    if (!s.submit(t)) {
      s.lost = true;  // the event thread reconnects
    }
  }
  s.state = CameraState::streaming;
  s.events = std::thread([&s] { s.event_loop(); });
  return {};
}

expected<Frame, Error> UsbTofCamera::pop(Duration timeout) {
  return impl_->pop(timeout);
}

expected<void, Error> UsbTofCamera::release_frame(const Frame& frame) {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::release_frame); !ok) {
    return ok;
  }
  if (frame.slot >= s.delivered.size()) {
    return unexpected(Error::wrong_state);
  }
  DepthFrame f;
  {
    const std::lock_guard lock(s.release_mutex);
    f = s.delivered[frame.slot];
  }
  f.slot = frame.slot;
  return s.stream->release(f);
}

expected<void, Error> UsbTofCamera::stop() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::stop); !ok) {
    return ok;
  }
  s.running.store(false);
  s.events.join();
  for (libusb_transfer* t : s.transfers) {
    libusb_cancel_transfer(t);  // LIBUSB_ERROR_NOT_FOUND for those not in flight: fine
  }
  // Let every cancelled transfer come back before their buffers may be touched again: up to
  // ~2 s of libusb's own (real-time) event waits, counted in turns rather than read from a
  // clock, so that a simulated clock standing still cannot make it wait for ever.
  constexpr int kDrainTurns = 2'000'000 / kEventMicroseconds;
  for (int turn = 0; s.in_flight > 0 && turn < kDrainTurns; ++turn) {
    timeval tv{0, kEventMicroseconds};
    libusb_handle_events_timeout_completed(s.context, &tv, nullptr);
  }
  s.queue->close();
  while (auto f = s.queue->try_pop()) {
    const bool released = release_frame(*f).has_value();
    LFR_ASSERT(released, "a queued frame was delivered and not yet handed back");
  }
  s.state = CameraState::configured;
  return {};
}

expected<void, Error> UsbTofCamera::release() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::release); !ok) {
    return ok;
  }
  s.close();
  s.state = CameraState::available;
  return {};
}

CameraState UsbTofCamera::state() const noexcept {
  return impl_->state.load();
}
const CameraStats& UsbTofCamera::stats() const noexcept {
  return impl_->stats;
}

TofFrameImages UsbTofCamera::images(const Frame& frame) const noexcept {
  Impl& s = *impl_;
  const std::lock_guard lock(s.release_mutex);
  if (frame.slot >= s.delivered.size()) {
    return {};
  }
  const DepthFrame& f = s.delivered[frame.slot];
  return {f.depth_m, f.amplitude, f.intensity};
}

}  // namespace lfr::hal
