#include "hil_gige.hpp"

#include <array>
#include <atomic>
#include <cstring>
#include <mutex>
#include <optional>
#include <random>
#include <thread>

#include "lfr/platform/build_config.hpp"
#include "lfr/platform/panic.hpp"
#if LFR_WITH_ARAVIS
#include "lfr/hal/gige/gige_camera.hpp"
#include "lfr/hal/gpio/strobe_stamps.hpp"
#include "lfr/hal/sim/emulated_tof_device.hpp"
#include "lfr/hal/sim/gige_simulator.hpp"
#include "lfr/hal/sync/rgbz_assembler.hpp"
#include "lfr/hal/tof/usb_tof_camera.hpp"
#endif

namespace lfr::tools {

#if LFR_WITH_ARAVIS

namespace {

constexpr std::size_t kTag = sizeof(std::uint64_t);  // the index, at the image's start
constexpr std::size_t kRing = 32;                    // exposures remembered: ~1 s at 30 fps

std::string what(const char* doing, hal::Error e) {
  return std::string(doing) + ": " + std::string(hal::message(e));
}

hal::RigCamera rig_camera(const lf::Intrinsics& k) {
  return hal::RigCamera{k.width, k.height, hal::Intrinsics{k.fx, k.fy, k.cx, k.cy}, {}};
}

}  // namespace

struct GigeScene::Impl {
  struct Entry {
    ShownFrame shown;
    std::array<std::uint8_t, kTag> under{};  // the image's bytes under the tag
    std::uint32_t trigger_id = 0;            // of the edge the exposure answered
    bool valid = false;
  };

  // In this order so that, however the object goes, the trigger stops first (it pulses the
  // simulator), the simulator (whose thread fills the ring and records strobes) next, then
  // the camera (which reads the strobes).
  GigeSceneOptions options;
  SceneRender render;
  const Clock* clock = nullptr;
  Timestamp t0{};
  hal::GigeSimulatorOptions sim_options;
  // Exposures of the simulators destroyed so far: the current one counts from there (its own
  // count starts at 0). Written only while no simulator runs.
  std::uint64_t base = 0;
  // Every fill, counted here rather than read from a simulator about to go (a fill between
  // the read and its threads' end would be missed).
  std::atomic<std::uint64_t> fills{0};
  GigeSceneStats stats;  // host side, but `shown`
  std::mutex mutex;      // the ring, between the fake camera's thread and the host's
  std::vector<Entry> ring;
  ShownFrame scratch;  // the fake camera's thread renders here, outside the lock
  // The id of the last edge that reached the camera's line (the exposure answers it).
  std::atomic<std::uint32_t> last_edge{0};
  std::atomic<std::uint64_t> edges{0};          // fired by the trigger
  std::atomic<std::uint64_t> edges_lost{0};     // the trigger_loss fault: never reached it
  std::atomic<std::uint64_t> edges_refused{0};  // no camera there to take it, or still busy
  // Scenario time of each edge, at id % kRing: what the ToF camera's exposure shows.
  std::array<std::atomic<double>, kRing> edge_t{};
  std::unique_ptr<hal::StrobeStamps> strobes;
  std::optional<hal::EmulatedTofDevice> tof_device;
  std::unique_ptr<hal::UsbTofCamera> tof;
  std::unique_ptr<hal::GigeCamera> camera;
  bool streaming = false;
  std::unique_ptr<hal::RgbzAssembler> rgbz;  // with the ToF camera: the pairs come from here
  std::mutex sim_mutex;  // the simulator, between plug() and the trigger's pulses
  std::unique_ptr<hal::GigeSimulator> sim;
  std::atomic<bool> triggering{false};
  std::thread trigger;  // last: joined first

  ~Impl() { stop_trigger(); }

  void stop_trigger() {
    triggering.store(false);
    if (trigger.joinable()) {
      trigger.join();
    }
  }

  // The host's GPIO trigger output, wired to the camera's Line0: an edge each frame period
  // on the scenario's clock, ids 1, 2, ...; with `trigger_loss`, an edge the line loses.
  void trigger_loop() {
    std::mt19937_64 rng(options.seed ^ 0x7a11'93e5ULL);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto period = std::chrono::duration_cast<Duration>(
        std::chrono::duration<double>(1.0 / options.frame_rate_hz));
    Timestamp next = clock->now();
    for (std::uint32_t id = 1; triggering.load(); ++id, next += period) {
      std::this_thread::sleep_for(next - clock->now());  // real time only (see the header)
      edges.fetch_add(1, std::memory_order_relaxed);
      if (unit(rng) < options.trigger_loss) {
        edges_lost.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      edge_t[id % kRing].store(std::chrono::duration<double>(clock->now() - t0).count());
      {
        const std::lock_guard lock(sim_mutex);
        last_edge.store(id);
        if (sim == nullptr || !sim->pulse()) {
          edges_refused.fetch_add(1, std::memory_order_relaxed);
        }
      }
      // Second: the ToF device may be rendering its last frame (under its lock) just now.
      if (tof_device) {
        tof_device->trigger(id);  // refused only when 4 of its frames wait unread
      }
    }
  }

  static void fill(void* self, std::uint64_t index, std::span<std::byte> image, std::uint32_t width,
                   std::uint32_t height, hal::PixelFormat format) {
    static_cast<Impl*>(self)->on_fill(index, image, width, height, format);
  }

  static void tof_fill(void* self, std::uint32_t trigger_id, std::span<float> distance_m,
                       std::span<float> reflectance) {
    auto& s = *static_cast<Impl*>(self);
    s.options.tof.render(s.edge_t[trigger_id % kRing].load(), distance_m, reflectance);
  }

  // The ToF camera on the USB path, acquired; the reason when it cannot be.
  expected<void, std::string> open_tof() {
    hal::EmulatedTofOptions o;
    o.triggered = true;
    o.period = std::chrono::microseconds(5000);  // exposure and readout
    o.scene = &Impl::tof_fill;
    o.scene_context = this;
    o.seed = options.seed;
    // The scenarios range from 0.5 m to 6 m: at an exposure for 6 m the 12-bit samples of
    // the cup at 0.5 m saturate, every pixel invalid (class accuracy 0.68 without this).
    o.auto_exposure = true;
    const lf::Intrinsics& k = options.tof.camera;
    auto device = hal::EmulatedTofDevice::create(static_cast<std::uint16_t>(k.width),
                                                 static_cast<std::uint16_t>(k.height), o);
    if (!device) {
      return unexpected(
          what("the emulated USB ToF camera (lfr hil runs itself under umockdev's "
               "preload library, libumockdev-preload.so.0)",
               device.error()));
    }
    tof_device.emplace(std::move(*device));
    hal::UsbTofOptions uo;
    uo.decoder.width = static_cast<std::uint16_t>(k.width);
    uo.decoder.height = static_cast<std::uint16_t>(k.height);
    uo.decoder.intrinsics = rig_camera(k).intrinsics;
    // Where nothing is in range the sensor sees only ambient light, whose noise alone reaches
    // the default threshold's amplitude now and then (a speckle of false depths on the
    // background); the objects, 5 to 6 m off, return ~30 to 40.
    uo.decoder.min_amplitude = 20.0f;
    uo.transfer_timeout = std::chrono::milliseconds(200);
    uo.clock = clock;
    auto t = hal::UsbTofCamera::create(uo);
    if (!t) {
      return unexpected(what("the USB ToF camera", t.error()));
    }
    tof = std::move(*t);
    if (auto r = tof->acquire(); !r) {
      return unexpected(what("acquiring the USB ToF camera", r.error()));
    }
    return {};
  }

  // Both cameras into the pairing, configured and streaming.
  expected<void, std::string> start_rgbz(const hal::CameraConfig& colour) {
    hal::RgbzConfig rc;
    rc.colour = rig_camera(options.camera);
    rc.depth = rig_camera(options.tof.camera);
    rc.extrinsics.translation = {-options.tof.baseline_m, 0.0f, 0.0f};
    // Over a lossy network a colour frame completes well after its depth (resends): the
    // depth waits for it up to half a second.
    rc.sync.max_wait = std::chrono::milliseconds(500);
    rc.sync.capacity = 16;
    rc.sync.clock = clock;
    rc.ready = 4;
    auto a = hal::RgbzAssembler::create(*camera, *tof, rc);
    if (!a) {
      return unexpected(what("the RGBz pairing", a.error()));
    }
    rgbz = std::move(*a);
    hal::CameraConfig depth;
    depth.width = options.tof.camera.width;
    depth.height = options.tof.camera.height;
    depth.format = hal::PixelFormat::depth_m32f;
    depth.buffers = 8;
    if (auto r = rgbz->configure(colour, depth); !r) {
      return unexpected(what("configuring the RGBz cameras", r.error()));
    }
    if (auto r = rgbz->start(); !r) {
      return unexpected(what("starting the RGBz cameras", r.error()));
    }
    return {};
  }

  void on_fill(std::uint64_t index, std::span<std::byte> image, std::uint32_t width,
               std::uint32_t height, hal::PixelFormat format) {
    const Timestamp exposed = clock->now();
    fills.fetch_add(1, std::memory_order_relaxed);
    const std::size_t bytes = std::size_t{width} * height * 3;
    if (format != hal::PixelFormat::rgb8 || width != options.camera.width ||
        height != options.camera.height || image.size() < bytes) {
      std::memset(image.data(), 0, image.size());  // not yet configured: nothing to show
      return;
    }
    const std::uint64_t n = base + index;
    const std::uint32_t id = last_edge.load();
    const std::span<std::uint8_t> rgb(reinterpret_cast<std::uint8_t*>(image.data()), bytes);
    scratch.index = n;
    scratch.t_s = std::chrono::duration<double>(exposed - t0).count();
    render(scratch.t_s, n, rgb, scratch);
    std::array<std::uint8_t, kTag> under{};
    std::memcpy(under.data(), rgb.data(), kTag);
    std::memcpy(rgb.data(), &n, kTag);
    {
      // Swapped in (same sizes: no allocation): the host waits for no rendering.
      const std::lock_guard lock(mutex);
      Entry& e = ring[n % kRing];
      std::swap(e.shown, scratch);
      e.under = under;
      e.trigger_id = id;
      e.valid = true;
    }
    // The exposure is a strobe on the camera's strobe output, read back by the host's GPIO.
    strobes->record(hal::StrobeEvent{0, static_cast<std::uint32_t>(n + 1), exposed, id});
  }

  expected<void, std::string> plug(bool present) {
    if (present == (sim != nullptr)) {
      return {};
    }
    const std::lock_guard lock(sim_mutex);
    if (!present) {
      sim.reset();  // joins the fake camera's threads: no fill() after this
      base = fills.load();
      return {};
    }
    auto s = hal::GigeSimulator::create(sim_options);
    if (!s) {
      return unexpected(what("the simulated camera on 127.0.0.1 / 127.0.0.2", s.error()));
    }
    sim = std::move(*s);
    return {};
  }
};

expected<std::unique_ptr<GigeScene>, std::string> GigeScene::create(const GigeSceneOptions& options,
                                                                    SceneRender render,
                                                                    const Clock& clock,
                                                                    Timestamp t0) {
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->render = std::move(render);
  impl->clock = &clock;
  impl->t0 = t0;
  impl->ring.resize(kRing);
  for (Impl::Entry& e : impl->ring) {
    e.shown.depth.assign(options.camera.pixels(), 0.0f);
  }
  impl->scratch.depth.assign(options.camera.pixels(), 0.0f);
  // Resends can hold a frame back for several periods; a strobe a second old answered a
  // frame that was lost unseen (the last ones before the camera went).
  auto strobes = hal::StrobeStamps::create(std::chrono::seconds(1));
  if (!strobes) {
    return unexpected(what("strobe stamps", strobes.error()));
  }
  impl->strobes = std::move(*strobes);
  impl->sim_options.packet_loss = options.packet_loss;
  impl->sim_options.seed = options.seed;
  impl->sim_options.scene = &Impl::fill;
  impl->sim_options.scene_context = impl.get();
  if (auto plugged = impl->plug(true); !plugged) {
    return unexpected(plugged.error());
  }
  hal::GigeCameraOptions co;
  co.device = impl->sim->device_address();
  co.interface_address = "127.0.0.1";
  co.clock = &clock;
  co.strobes = impl->strobes.get();
  co.trigger_line = "Line0";  // where the simulator takes the trigger's edges
  auto camera = hal::GigeCamera::create(co);
  if (!camera) {
    return unexpected(what("the GigE camera", camera.error()));
  }
  impl->camera = std::move(*camera);
  if (options.tof.render) {
    if (auto opened = impl->open_tof(); !opened) {
      return unexpected(opened.error());
    }
  }
  hal::CameraConfig config;
  config.width = options.camera.width;
  config.height = options.camera.height;
  config.format = hal::PixelFormat::rgb8;
  config.frame_rate_hz = options.frame_rate_hz;
  config.buffers = 8;
  config.trigger = hal::TriggerMode::hardware;
  if (auto r = impl->camera->acquire(); !r) {
    return unexpected(what("acquiring the GigE camera", r.error()));
  }
  if (impl->tof) {
    if (auto started = impl->start_rgbz(config); !started) {
      return unexpected(started.error());
    }
  } else if (auto r = impl->camera->configure(config); !r) {
    return unexpected(what("configuring the GigE camera", r.error()));
  } else if (auto s = impl->camera->start(); !s) {
    return unexpected(what("starting the GigE camera", s.error()));
  }
  impl->streaming = true;
  impl->triggering.store(true);
  impl->trigger = std::thread([s = impl.get()] { s->trigger_loop(); });
  return std::unique_ptr<GigeScene>(new GigeScene(std::move(impl)));
}

GigeScene::GigeScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

GigeScene::~GigeScene() {
  Impl& s = *impl_;
  stop();
  s.rgbz.reset();  // it holds both cameras
  for (hal::Camera* c :
       {static_cast<hal::Camera*>(s.camera.get()), static_cast<hal::Camera*>(s.tof.get())}) {
    if (c != nullptr && c->state() == hal::CameraState::acquired) {
      const bool released = c->release().has_value();
      LFR_ASSERT(released, "a stopped camera is released");
    }
  }
  s.camera.reset();
  s.tof.reset();
  s.sim.reset();
  s.tof_device.reset();
}

expected<void, std::string> GigeScene::plug(bool present) {
  return impl_->plug(present);
}

bool GigeScene::next(Duration timeout, std::span<std::uint8_t> rgb, ShownFrame& shown,
                     hal::FrameInfo& info) {
  Impl& s = *impl_;
  // One frame, from the camera or (with the ToF camera) the pairing, with its depth.
  std::optional<hal::Frame> single;
  std::optional<hal::RgbzFrame> pair;
  if (s.rgbz) {
    if (auto p = s.rgbz->pop(timeout)) {
      pair = *p;
    }
  } else if (auto f = s.camera->pop(timeout)) {
    single = *f;
  }
  if (!single && !pair) {
    return false;
  }
  const hal::Frame& f = pair ? pair->colour : *single;
  ++s.stats.popped;
  info = f.info;
  std::uint64_t n = 0;
  std::memcpy(&n, f.data.data(), kTag);
  bool found = false;
  std::uint32_t edge = 0;
  {
    const std::lock_guard lock(s.mutex);
    const Impl::Entry& e = s.ring[n % kRing];
    if (e.valid && e.shown.index == n && rgb.size() == f.data.size()) {
      shown.index = n;
      shown.t_s = e.shown.t_s;
      shown.truth_class = e.shown.truth_class;
      shown.truth = e.shown.truth;
      if (pair && pair->depth_m.size() == shown.depth.size()) {
        std::copy(pair->depth_m.begin(), pair->depth_m.end(), shown.depth.begin());
      } else {
        shown.depth = e.shown.depth;  // same size: no allocation
      }
      std::memcpy(rgb.data(), f.data.data(), rgb.size());
      std::memcpy(rgb.data(), e.under.data(), kTag);
      edge = e.trigger_id;
      found = true;
    }
  }
  const bool released =
      pair ? s.rgbz->release(*pair).has_value() : s.camera->release_frame(f).has_value();
  LFR_ASSERT(released, "a popped frame goes back once");
  if (!found) {
    ++s.stats.untagged;
    return false;
  }
  if (info.trigger_id != edge) {
    ++s.stats.trigger_mismatches;
  }
  return true;
}

void GigeScene::stop() {
  Impl& s = *impl_;
  s.stop_trigger();
  if (s.streaming) {
    const bool stopped = s.rgbz ? s.rgbz->stop().has_value() : s.camera->stop().has_value();
    LFR_ASSERT(stopped, "a streaming camera stops");
    s.streaming = false;
  }
}

GigeSceneStats GigeScene::stats() const {
  GigeSceneStats s = impl_->stats;
  s.shown = impl_->fills.load();
  s.edges = impl_->edges.load();
  s.edges_lost = impl_->edges_lost.load();
  s.edges_refused = impl_->edges_refused.load();
  return s;
}

const hal::CameraStats& GigeScene::camera_stats() const {
  return impl_->camera->stats();
}

GigeSceneTofStats GigeScene::tof_stats() const {
  const Impl& s = *impl_;
  GigeSceneTofStats t;
  if (!s.rgbz) {
    return t;
  }
  const hal::StreamStats& tof = s.tof->stats().frames;
  const hal::RgbzStats& r = s.rgbz->stats();
  t.sent = s.tof_device->frames_sent();
  t.received = tof.received.value();
  t.dropped = tof.dropped_total();
  t.pairs = r.frames.received.value();
  t.pairs_by_time = r.sync->pairs_by_time.value();
  t.colour_unpaired = r.sync->colour.dropped_total();
  t.depth_unpaired = r.sync->depth.dropped_total();
  t.pairs_dropped = r.frames.dropped_total();
  return t;
}

std::uint64_t GigeScene::colour_dropped_for(hal::DropReason reason) const {
  const Impl& s = *impl_;
  if (!s.rgbz) {
    // Completed but never popped: still queued when the camera stopped.
    const std::uint64_t completed = s.camera->stats().frames.completed.value();
    return reason == hal::DropReason::stopped && completed > s.stats.popped
               ? completed - s.stats.popped
               : 0;
  }
  const hal::RgbzStats& r = s.rgbz->stats();
  return r.sync->colour.dropped_for(reason) + r.frames.dropped_for(reason);
}

#else  // without Aravis there is no simulated GigE camera

struct GigeScene::Impl {
  hal::CameraStats none;
};

expected<std::unique_ptr<GigeScene>, std::string> GigeScene::create(const GigeSceneOptions&,
                                                                    SceneRender, const Clock&,
                                                                    Timestamp) {
  return unexpected(std::string(
      "camera.transport = \"gige\" needs Aravis, which this build lacks (lfr --version)"));
}
GigeScene::GigeScene(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GigeScene::~GigeScene() = default;
expected<void, std::string> GigeScene::plug(bool) {
  return {};
}
bool GigeScene::next(Duration, std::span<std::uint8_t>, ShownFrame&, hal::FrameInfo&) {
  return false;
}
void GigeScene::stop() {}
GigeSceneStats GigeScene::stats() const {
  return {};
}
const hal::CameraStats& GigeScene::camera_stats() const {
  return impl_->none;
}
GigeSceneTofStats GigeScene::tof_stats() const {
  return {};
}
std::uint64_t GigeScene::colour_dropped_for(hal::DropReason) const {
  return 0;
}

#endif

}  // namespace lfr::tools
