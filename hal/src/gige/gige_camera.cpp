#include "lfr/hal/gige/gige_camera.hpp"

#include <arv.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/streaming_camera.hpp"
#include "gige/gige_pixel_format.hpp"
#include "gige/gige_status.hpp"
#include "gige/gio_udp.hpp"
#include "lfr/hal/core/buffer_pool.hpp"
#include "lfr/hal/core/camera_state.hpp"
#include "lfr/hal/core/frame_queue.hpp"
#include "lfr/hal/gige/gvsp_block_id.hpp"
#include "lfr/platform/panic.hpp"
#include "lfr/platform/steady_clock.hpp"

namespace lfr::hal {
namespace {

constexpr guint64 kPopMicroseconds = 20'000;  // the receiver's turn: frames, stats, watchdog
// Looking for a device that is gone: a short wait, since none will answer and the backoff sets
// the pace. Checking one that may be busy (a quiet stream): longer, and twice, since its answer
// queues behind Aravis's own control requests, and a false "lost" costs a reconnect.
constexpr gint64 kProbeMicroseconds = 100'000;
constexpr gint64 kLivenessMicroseconds = 250'000;
// The first open asks a few times: a device just powered up (or a simulated one just started
// under a sanitizer) may miss the first 100 ms, and giving up then would fail the caller.
constexpr int kOpenProbeTries = 5;
// The standard socket's receive buffer: this many frames, at most kMaxSocketBufferBytes.
constexpr std::size_t kSocketBufferFrames = 4;
constexpr std::size_t kMaxSocketBufferBytes = 64U << 20U;
// Devices answer a discovery at once; one that does not within this is not there.
constexpr gint64 kDiscoveryMicroseconds = 500'000;

}  // namespace

// A named namespace, not an anonymous one: Impl (declared in the header) holds these, and a
// type with linkage must not use types without it (GCC's -Wsubobject-linkage, seen in a
// unity build).
namespace gige_detail {

// Unreferences Aravis objects on a thread of its own: closing a device that is gone waits out
// Aravis's control timeouts (seconds), which must not hold up the caller. Their finalisers
// still talk to the device (the stream writes its channel's port to 0, the device gives up
// control), so a reconnect waits for them before it opens the device again: a camera that
// came back must not hear the old connection's last words after the new one set it up.
class Reaper {
 public:
  Reaper() : thread_([this] { run(); }) {}
  Reaper(const Reaper&) = delete;
  Reaper& operator=(const Reaper&) = delete;
  ~Reaper() {
    {
      const std::lock_guard lock(mutex_);
      done_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  // Takes over one reference; false (and unreferenced here) when the queue is full.
  void give(gpointer object) noexcept {
    {
      const std::lock_guard lock(mutex_);
      if (count_ < pending_.size()) {
        pending_[count_++] = object;
        object = nullptr;
      }
    }
    if (object != nullptr) {
      g_object_unref(object);
    }
    wake_.notify_one();
  }

  // Waits until every object given so far is finalised (true), or until `keep_waiting` turns
  // false (false; looked at every kDrainSliceMilliseconds).
  bool drain(const std::atomic<bool>& keep_waiting) noexcept {
    std::unique_lock lock(mutex_);
    while (count_ > 0 || busy_) {
      if (!keep_waiting.load()) {
        return false;
      }
      idle_.wait_for(lock, std::chrono::milliseconds(kDrainSliceMilliseconds));
    }
    return true;
  }

 private:
  static constexpr int kDrainSliceMilliseconds = 20;

  void run() noexcept {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return count_ > 0 || done_; });
      if (count_ == 0) {
        return;
      }
      // First in, first out: a connection's stream before its camera.
      gpointer object = pending_[0];
      std::move(pending_.begin() + 1, pending_.begin() + static_cast<std::ptrdiff_t>(count_),
                pending_.begin());
      --count_;
      busy_ = true;
      lock.unlock();
      g_object_unref(object);
      lock.lock();
      busy_ = false;
      if (count_ == 0) {
        idle_.notify_all();
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::array<gpointer, 16> pending_{};
  std::size_t count_ = 0;
  bool busy_ = false;  // an object taken from pending_ is being finalised
  bool done_ = false;
  std::thread thread_;
};

enum class Slot : std::uint8_t { idle, queued, delivered };

}  // namespace gige_detail

struct GigeCamera::Impl : detail::StreamingCamera {
  using Reaper = gige_detail::Reaper;
  using Slot = gige_detail::Slot;
  GigeCameraOptions options;
  std::size_t frame_bytes = 0;
  std::optional<BufferPool> pool;
  std::unique_ptr<Reaper> reaper;

  std::mutex mutex;  // guards camera, stream, slots, control_lost between receiver and consumer
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  std::vector<ArvBuffer*> buffers;  // one per pool slot, our reference
  std::vector<Slot> slots;
  std::string control_address;    // the device's, for the probe
  std::string discovery_target;   // where a discovery by name goes
  bool by_name = false;           // options.device is a serial number or user-defined name
  std::string interface_address;  // ours

  std::atomic<bool> control_lost{false};
  std::atomic<bool> receiving{false};
  std::thread receiver;

  // Receiver thread only.
  GvspGapCounter gap_counter;
  guint64 seen_missing = 0;
  guint64 seen_requests = 0;
  guint64 seen_resent = 0;
  Timestamp last_buffer{};
  bool buffer_since_start = false;  // the stall rule waits for the stream's first buffer

  ~Impl() {
    if (receiver.joinable()) {
      receiving.store(false);
      receiver.join();
    }
    close_device();
    for (ArvBuffer*& b : buffers) {
      detail::unref(b);
    }
  }

  static void on_control_lost(ArvDevice* /*device*/, gpointer self) {
    static_cast<Impl*>(self)->control_lost.store(true);
  }

  // Opened by serial number or user-defined name (found by discovery), not by address.
  [[nodiscard]] static bool names_a_device(const GigeCameraOptions& options) noexcept {
    if (options.interface_address.empty()) {
      return false;
    }
    GInetAddress* a = g_inet_address_new_from_string(options.device.c_str());
    const bool address = a != nullptr;
    detail::unref(a);
    return !address;
  }

  // Opens the device (found by discovery when named, else probed `probe_tries` times at its
  // address first); the camera is ours on success.
  expected<void, Error> open_device(int probe_tries) {
    GError* error = nullptr;
    ArvCamera* cam = nullptr;
    if (!options.interface_address.empty()) {
      std::string address = options.device;
      if (by_name) {
        // Found where it answers now (it may have come back with another address).
        auto found = detail::gvcp_find_device(options.interface_address, discovery_target,
                                              options.device, kDiscoveryMicroseconds);
        if (!found) {
          return unexpected(Error::device_not_found);
        }
        address = *found;
      }
      GInetAddress* iface = g_inet_address_new_from_string(options.interface_address.c_str());
      GInetAddress* dev = g_inet_address_new_from_string(address.c_str());
      if (iface == nullptr || dev == nullptr) {
        detail::unref(iface);
        detail::unref(dev);
        return unexpected(Error::invalid_configuration);
      }
      // A quick probe first: Aravis takes seconds to give up on an absent device.
      if (!by_name && !detail::gvcp_device_answers(options.interface_address, address,
                                                   kProbeMicroseconds, probe_tries)) {
        detail::unref(iface);
        detail::unref(dev);
        return unexpected(Error::device_not_found);
      }
      ArvDevice* device = arv_gv_device_new(iface, dev, &error);
      detail::unref(iface);
      detail::unref(dev);
      if (device != nullptr) {
        cam = arv_camera_new_with_device(device, &error);  // takes its own reference
        g_object_unref(device);
      }
    } else {
      cam = arv_camera_new(options.device.c_str(), &error);
    }
    g_clear_error(&error);
    if (cam == nullptr) {
      return unexpected(Error::device_not_found);
    }
    ArvDevice* device = arv_camera_get_device(cam);
    if (detail::is_a(device, ARV_TYPE_GV_DEVICE)) {
      if (!options.packet_socket) {
        arv_gv_device_set_stream_options(ARV_GV_DEVICE(device),
                                         ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
      }
      control_address =
          detail::address_string(arv_gv_device_get_device_address(ARV_GV_DEVICE(device)));
      interface_address =
          detail::address_string(arv_gv_device_get_interface_address(ARV_GV_DEVICE(device)));
    }
    g_signal_connect(device, "control-lost", G_CALLBACK(on_control_lost), this);
    const std::lock_guard lock(mutex);
    camera = cam;
    control_lost.store(false);
    return {};
  }

  expected<void, Error> apply_config() {
    const auto format = detail::to_arv_pixel_format(config.format);
    if (!format) {
      return unexpected(Error::unsupported_format);
    }
    GError* error = nullptr;
    arv_camera_set_region(camera, 0, 0, static_cast<gint>(config.width),
                          static_cast<gint>(config.height), &error);
    if (error == nullptr) {
      arv_camera_set_pixel_format(camera, *format, &error);
      if (error != nullptr || arv_camera_get_pixel_format(camera, nullptr) != *format) {
        g_clear_error(&error);
        return unexpected(Error::unsupported_format);
      }
    }
    // The rate first: Aravis's set_frame_rate clears the triggers (set after it, a triggered
    // camera ran free at the rate instead).
    if (error == nullptr) {
      arv_camera_set_frame_rate(camera, config.frame_rate_hz, &error);
    }
    if (error == nullptr) {
      if (config.trigger == TriggerMode::free_running) {
        arv_camera_clear_triggers(camera, &error);
      } else {
        arv_camera_set_trigger(
            camera,
            config.trigger == TriggerMode::software ? "Software" : options.trigger_line.c_str(),
            &error);
      }
    }
    const bool failed = error != nullptr;
    g_clear_error(&error);
    if (failed) {
      return unexpected(Error::invalid_configuration);
    }
    gint x = 0;
    gint y = 0;
    gint w = 0;
    gint h = 0;
    arv_camera_get_region(camera, &x, &y, &w, &h, &error);
    const guint payload = arv_camera_get_payload(camera, &error);
    const bool read_failed = error != nullptr;
    g_clear_error(&error);
    if (read_failed) {
      return unexpected(Error::io_error);
    }
    if (w != static_cast<gint>(config.width) || h != static_cast<gint>(config.height) ||
        arv_camera_get_pixel_format(camera, nullptr) != *format || payload != frame_bytes) {
      return unexpected(Error::invalid_configuration);  // the device rounded or refused
    }
    return {};
  }

  // Creates the stream, gives it every buffer the consumer does not hold, and starts.
  expected<void, Error> start_stream() {
    GError* error = nullptr;
    ArvStream* s = arv_camera_create_stream(camera, nullptr, nullptr, &error);
    g_clear_error(&error);
    if (s == nullptr) {
      return unexpected(Error::io_error);
    }
    if (detail::is_a(s, ARV_TYPE_GV_STREAM)) {
      // A frame's packets arrive in a burst. Aravis leaves a standard socket's receive buffer
      // at the kernel's default (~208 KiB), less than one VGA frame, so every frame overflows
      // it and lives on resends; ask for a few frames' worth (the kernel caps it at
      // net.core.rmem_max). A packet socket has a ring buffer of its own.
      const auto socket_buffer = static_cast<gint>(
          std::min<std::size_t>(kSocketBufferFrames * frame_bytes, kMaxSocketBufferBytes));
      g_object_set(s, "packet-resend", ARV_GV_STREAM_PACKET_RESEND_ALWAYS, "socket-buffer",
                   ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size", socket_buffer, nullptr);
    }
    {
      const std::lock_guard lock(mutex);
      stream = s;
      for (std::size_t i = 0; i < slots.size(); ++i) {
        if (slots[i] != Slot::delivered) {
          slots[i] = Slot::queued;
          arv_stream_push_buffer(stream, ARV_BUFFER(g_object_ref(buffers[i])));
        }
      }
    }
    gap_counter.reset();
    seen_missing = seen_requests = seen_resent = 0;
    last_buffer = clock->now();
    buffer_since_start = false;
    arv_camera_start_acquisition(camera, &error);
    const bool failed = error != nullptr;
    g_clear_error(&error);
    if (failed) {
      return unexpected(Error::io_error);
    }
    return {};
  }

  // The stream, taken out of reach of release_frame(); the buffers it held are idle (closing it
  // drops its references, ours remain).
  ArvStream* take_stream() {
    const std::lock_guard lock(mutex);
    ArvStream* s = stream;
    stream = nullptr;
    for (Slot& slot : slots) {
      if (slot == Slot::queued) {
        slot = Slot::idle;
      }
    }
    return s;
  }

  // Stops the stream thread (quick), takes the buffers back, and leaves the slow part of
  // closing to the reaper. `gone`: the device no longer answers, so it is not told to stop.
  void close_device(bool gone = false) {
    ArvCamera* c = nullptr;
    {
      const std::lock_guard lock(mutex);
      c = camera;
      camera = nullptr;
    }
    ArvStream* s = take_stream();
    if (c != nullptr && s != nullptr && !gone) {
      arv_camera_stop_acquisition(c, nullptr);
    }
    if (s != nullptr && gone) {
      // Closing a stream whose device is gone takes seconds, so the reaper does it; first
      // the buffers come back (stopping the thread moves them to the output queue), then
      // the thread runs again with nothing to fill, for the stream's own shutdown to stop.
      arv_stream_stop_thread(s, FALSE);
      while (ArvBuffer* b = arv_stream_try_pop_buffer(s)) {
        g_object_unref(b);  // the stream's reference; ours stays in `buffers`
      }
      arv_stream_start_thread(s);
    }
    if (c != nullptr) {
      g_signal_handlers_disconnect_by_data(arv_camera_get_device(c), this);
    }
    for (gpointer object : {static_cast<gpointer>(s), static_cast<gpointer>(c)}) {
      if (object == nullptr) {
        continue;
      }
      if (reaper != nullptr && gone) {
        reaper->give(object);
      } else {
        g_object_unref(object);
      }
    }
  }

  void poll_statistics() noexcept {
    if (!detail::is_a(stream, ARV_TYPE_GV_STREAM)) {
      return;
    }
    const auto update = [this](const char* name, guint64& seen, Counter& counter) {
      const guint64 now = arv_stream_get_info_uint64_by_name(stream, name);
      if (now > seen) {
        counter.add(now - seen);
      }
      seen = now;
    };
    update("n_missing_packets", seen_missing, stats.missing_packets);
    update("n_resend_requests", seen_requests, stats.resend_requests);
    update("n_resent_packets", seen_resent, stats.resent_packets);
  }

  void on_buffer(ArvBuffer* buffer) noexcept {
    const Timestamp now = clock->now();
    last_buffer = now;
    buffer_since_start = true;
    // User data points at the buffer's entry in `slots` (fixed since configure()).
    const auto slot = static_cast<std::size_t>(
        static_cast<const Slot*>(arv_buffer_get_user_data(buffer)) - slots.data());
    const std::uint64_t block = arv_buffer_get_frame_id(buffer);
    guint64 completed = 0;
    guint64 failures = 0;
    guint64 underruns = 0;
    arv_stream_get_statistics(stream, &completed, &failures, &underruns);
    const ArvBufferStatus status = arv_buffer_get_status(buffer);
    const GvspGaps gaps =
        gap_counter.on_buffer(block, status == ARV_BUFFER_STATUS_SUCCESS, underruns);
    stats.frames.drop(DropReason::pool_exhausted, gaps.no_buffer);
    stats.frames.drop(DropReason::sequence_gap, gaps.lost);

    std::optional<DropReason> reason = detail::drop_reason(status);
    if (!reason && (arv_buffer_get_payload_type(buffer) != ARV_BUFFER_PAYLOAD_TYPE_IMAGE ||
                    arv_buffer_get_image_width(buffer) != static_cast<gint>(config.width) ||
                    arv_buffer_get_image_height(buffer) != static_cast<gint>(config.height))) {
      reason = DropReason::wrong_geometry;
    }
    // A dropped frame takes its strobe too, so that the next frame cannot.
    const std::uint32_t trigger_id =
        options.strobes != nullptr ? options.strobes->stamp(now, gaps.lost + gaps.no_buffer) : 0;
    if (reason) {
      stats.frames.drop(*reason);
      const std::lock_guard lock(mutex);
      arv_stream_push_buffer(stream, buffer);  // straight back: nothing to deliver
      return;
    }
    Frame frame;
    frame.info.sensor_id = config.sensor_id;
    frame.info.sequence = static_cast<std::uint32_t>(block);
    frame.info.device_time_ns = arv_buffer_get_timestamp(buffer);
    frame.info.host_time = now;
    frame.info.trigger_id = trigger_id;
    frame.info.format = config.format;
    frame.info.width = config.width;
    frame.info.height = config.height;
    frame.info.stride = std::size_t{config.width} * bytes_per_pixel(config.format);
    frame.slot = slot;
    frame.data = pool->buffer(slot).first(frame_bytes);
    {
      const std::lock_guard lock(mutex);
      slots[slot] = Slot::delivered;
    }
    g_object_unref(buffer);  // the stream's reference; it is ours until released
    stats.frames.complete();
    if (config.on_frame != nullptr) {
      config.on_frame(config.on_frame_context, frame);
    } else {
      const bool queued = queue->push(frame);
      LFR_ASSERT(queued, "the frame queue holds as many frames as there are slots");
    }
  }

  // The device is lost when Aravis says so; or when a stream that has buffers to fill went
  // quiet and the device does not answer; or when a free-running stream that was running stays
  // quiet three times as long although the device answers: a camera that restarted faster than
  // we noticed is alive but no longer streams to us, and only opening it again sets its stream
  // up. (A stream just (re)started gets no such deadline: a slow first frame is not a stall.)
  // A triggered camera is quiet whenever its line is, so it is only asked, once a quiet period.
  bool lost() {
    if (control_lost.load()) {
      return true;
    }
    {
      const std::lock_guard lock(mutex);
      if (std::none_of(slots.begin(), slots.end(), [](Slot s) { return s == Slot::queued; })) {
        last_buffer = clock->now();  // the consumer holds every buffer: quiet is expected
        return false;
      }
    }
    const auto quiet = std::max<Duration>(
        options.watchdog, std::chrono::duration_cast<Duration>(
                              std::chrono::duration<double>(10.0 / config.frame_rate_hz)));
    const Duration silent = clock->now() - last_buffer;
    if (silent <= quiet) {
      return false;
    }
    if (config.trigger != TriggerMode::free_running) {
      last_buffer = clock->now();  // the next question a quiet period on
      return !detail::gvcp_device_answers(interface_address, control_address, kLivenessMicroseconds,
                                          2);
    }
    if (buffer_since_start && silent > 3 * quiet) {
      return true;
    }
    return !detail::gvcp_device_answers(interface_address, control_address, kLivenessMicroseconds,
                                        2);
  }

  void reconnect() {
    close_device(true);
    gap_counter.reset();
    const bool back = detail::retry_with_backoff(
        receiving, options.reconnect_backoff_min, options.reconnect_backoff_max, [this] {
          // The old connection finalised first (quick once the device answers again).
          if (!reaper->drain(receiving)) {
            return false;
          }
          // One probe (or discovery, which follows a new address) a turn: the backoff
          // retries. A device opened through Aravis by its own name is probed where it was,
          // since Aravis takes seconds to give up on one that is absent.
          const bool may_answer = !options.interface_address.empty() ||
                                  detail::gvcp_device_answers(interface_address, control_address,
                                                              kProbeMicroseconds, 1);
          if (may_answer && open_device(1) && apply_config() && start_stream()) {
            return true;
          }
          close_device(true);
          return false;
        });
    if (back) {
      stats.reconnects.add();
    }
  }

  void receive_loop() {
    while (receiving.load()) {
      ArvStream* s = nullptr;
      {
        const std::lock_guard lock(mutex);
        s = stream;
      }
      ArvBuffer* buffer =
          s != nullptr ? arv_stream_timeout_pop_buffer(s, kPopMicroseconds) : nullptr;
      if (buffer != nullptr) {
        on_buffer(buffer);
      }
      poll_statistics();
      if (buffer == nullptr && receiving.load() && lost()) {
        poll_statistics();
        reconnect();
      }
    }
  }
};

expected<std::unique_ptr<GigeCamera>, Error> GigeCamera::create(const GigeCameraOptions& options) {
  if (options.device.empty() || options.trigger_line.empty() ||
      !detail::valid_backoff(options.reconnect_backoff_min, options.reconnect_backoff_max)) {
    return unexpected(Error::invalid_configuration);
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->by_name = Impl::names_a_device(options);
  impl->discovery_target = options.discovery_address.empty()
                               ? detail::interface_broadcast(options.interface_address)
                               : options.discovery_address;
  impl->use_clock(options.clock);
  return std::unique_ptr<GigeCamera>(new GigeCamera(std::move(impl)));
}

GigeCamera::GigeCamera(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

GigeCamera::~GigeCamera() {
  if (impl_->state == CameraState::streaming) {
    const bool stopped = stop().has_value();
    LFR_ASSERT(stopped, "a streaming camera stops");
  }
}

expected<void, Error> GigeCamera::acquire() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::acquire); !ok) {
    return ok;
  }
  if (auto opened = s.open_device(kOpenProbeTries); !opened) {
    return opened;
  }
  s.reaper = std::make_unique<Impl::Reaper>();
  s.state = CameraState::acquired;
  return {};
}

expected<void, Error> GigeCamera::configure(const CameraConfig& config) {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::configure); !ok) {
    return ok;
  }
  if (config.width == 0 || config.height == 0 || config.buffers == 0 ||
      !(config.frame_rate_hz > 0.0)) {
    return unexpected(Error::invalid_configuration);
  }
  s.config = config;
  s.frame_bytes = std::size_t{config.width} * config.height * bytes_per_pixel(config.format);
  if (auto applied = s.apply_config(); !applied) {
    return applied;
  }
  auto pool = BufferPool::create(config.buffers, s.frame_bytes);
  auto queue = FrameQueue::create(config.buffers);
  if (!pool || !queue) {
    return unexpected(Error::invalid_configuration);
  }
  for (ArvBuffer*& b : s.buffers) {
    detail::unref(b);
  }
  s.pool.emplace(std::move(*pool));
  s.queue.emplace(std::move(*queue));
  s.buffers.assign(config.buffers, nullptr);
  s.slots.assign(config.buffers, Impl::Slot::idle);
  for (std::size_t i = 0; i < config.buffers; ++i) {
    // Aravis writes straight into the pool's memory; user data names the slot.
    s.buffers[i] =
        arv_buffer_new_full(s.frame_bytes, s.pool->buffer(i).data(), &s.slots[i], nullptr);
  }
  s.state = CameraState::configured;
  return {};
}

expected<void, Error> GigeCamera::start() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::start); !ok) {
    return ok;
  }
  if (s.camera == nullptr) {
    return unexpected(Error::device_lost);
  }
  s.queue->open();
  if (auto started = s.start_stream(); !started) {
    return started;
  }
  s.state = CameraState::streaming;  // before the receiver can deliver a frame
  s.receiving.store(true);
  s.receiver = std::thread([&s] { s.receive_loop(); });
  return {};
}

expected<Frame, Error> GigeCamera::pop(Duration timeout) {
  return impl_->pop(timeout);
}

expected<void, Error> GigeCamera::release_frame(const Frame& frame) {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::release_frame); !ok) {
    return ok;
  }
  const std::lock_guard lock(s.mutex);
  if (frame.slot >= s.slots.size() || s.slots[frame.slot] != Impl::Slot::delivered) {
    return unexpected(Error::wrong_state);
  }
  if (s.stream != nullptr) {
    s.slots[frame.slot] = Impl::Slot::queued;
    arv_stream_push_buffer(s.stream, ARV_BUFFER(g_object_ref(s.buffers[frame.slot])));
  } else {
    s.slots[frame.slot] = Impl::Slot::idle;  // reconnecting: the new stream takes it
  }
  return {};
}

expected<void, Error> GigeCamera::stop() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::stop); !ok) {
    return ok;
  }
  s.receiving.store(false);
  s.receiver.join();
  s.poll_statistics();
  s.queue->close();
  // Frames still queued were completed; they go back with the stream's other buffers.
  while (auto f = s.queue->try_pop()) {
    const std::lock_guard lock(s.mutex);
    s.slots[f->slot] = Impl::Slot::idle;
  }
  ArvStream* stream = s.take_stream();
  if (s.camera != nullptr) {
    GError* error = nullptr;
    arv_camera_stop_acquisition(s.camera, &error);
    g_clear_error(&error);
  }
  if (stream != nullptr) {
    g_object_unref(stream);  // stops its thread, drops its references to our buffers
  }
  s.state = CameraState::configured;
  return {};
}

expected<void, Error> GigeCamera::release() {
  Impl& s = *impl_;
  if (auto ok = s.advance(CameraCall::release); !ok) {
    return ok;
  }
  s.close_device();
  s.reaper.reset();
  s.state = CameraState::available;
  return {};
}

CameraState GigeCamera::state() const noexcept {
  return impl_->state.load();
}
const CameraStats& GigeCamera::stats() const noexcept {
  return impl_->stats;
}

}  // namespace lfr::hal
