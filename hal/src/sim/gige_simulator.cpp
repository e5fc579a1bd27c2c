#include "lfr/hal/sim/gige_simulator.hpp"

#include <arv.h>

#include <atomic>

#include "gige/gige_pixel_format.hpp"
#include "lfr/hal/sim/test_pattern.hpp"
#include "sim/gvsp_relay.hpp"

namespace lfr::hal {

struct GigeSimulator::Impl {
  GigeSimulatorOptions options;
  std::unique_ptr<detail::GvspRelay> relay;
  // Read by the fake camera's thread in fill(); replaced by restart().
  std::atomic<ArvGvFakeCamera*> camera{nullptr};
  std::atomic<std::uint64_t> frames{0};

  ~Impl() {
    if (ArvGvFakeCamera* c = camera.load(); c != nullptr) {
      g_object_unref(c);  // stops its threads
    }
  }

  // (Re)starts the fake camera: the old one, if any, is stopped first (its socket closed).
  expected<void, Error> start_camera();
};

namespace {

void fill(ArvBuffer* buffer, void* context, guint32 /*exposure_us*/, guint32 /*gain*/,
          ArvPixelFormat arv_format) {
  auto& impl = *static_cast<GigeSimulator::Impl*>(context);
  const auto format = detail::from_arv_pixel_format(arv_format);
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(impl.camera.load());
  guint32 width = 0;
  guint32 height = 0;
  arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_WIDTH, &width);
  arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_HEIGHT, &height);
  // The fake camera fills before it sets the buffer's received size, so the size to trust
  // is its payload, which is what it allocated the buffer with.
  size_t ignored = 0;
  auto* data = static_cast<std::byte*>(const_cast<void*>(arv_buffer_get_data(buffer, &ignored)));
  const std::size_t size = arv_fake_camera_get_payload(fake);
  if (!format || data == nullptr || std::size_t{width} * height * bytes_per_pixel(*format) > size) {
    return;  // a format the scene cannot draw: the fake camera's own content goes out
  }
  const std::uint64_t index = impl.frames.fetch_add(1);
  const std::span<std::byte> image(data, size);
  if (impl.options.scene != nullptr) {
    impl.options.scene(impl.options.scene_context, index, image, width, height, *format);
  } else {
    fill_test_pattern(image, width, height, *format, index);
  }
}

}  // namespace

expected<void, Error> GigeSimulator::Impl::start_camera() {
  if (ArvGvFakeCamera* old = camera.load(); old != nullptr) {
    g_object_unref(old);  // joins its threads (no fill() after this) and closes its socket
    camera.store(nullptr);
  }
  ArvGvFakeCamera* c =
      arv_gv_fake_camera_new(options.camera_address.c_str(), options.serial.c_str());
  if (c == nullptr || !arv_gv_fake_camera_is_running(c)) {
    if (c != nullptr) {
      g_object_unref(c);
    }
    return unexpected(Error::io_error);  // the address is not local, or its port is taken
  }
  camera.store(c);
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(c);
  arv_fake_camera_set_fill_pattern(fake, fill, this);
  // Triggered, the fake camera looks at its trigger this often: an exposure within a
  // millisecond of the edge (its default, 25 Hz, would quantise a 30 fps trigger).
  arv_fake_camera_set_trigger_frequency(fake, 1000.0);
  return {};
}

expected<std::unique_ptr<GigeSimulator>, Error> GigeSimulator::create(
    const GigeSimulatorOptions& o) {
  if (!(o.packet_loss >= 0.0 && o.packet_loss < 1.0) || o.resend_cache_packets == 0 ||
      o.serial.empty()) {
    return unexpected(Error::invalid_configuration);
  }
  auto impl = std::make_unique<Impl>();
  impl->options = o;
  auto relay = detail::GvspRelay::create({.device_address = o.device_address,
                                          .camera_address = o.camera_address,
                                          .loss = o.packet_loss,
                                          .seed = o.seed,
                                          .cache_packets = o.resend_cache_packets});
  if (!relay) {
    return unexpected(relay.error());
  }
  impl->relay = std::move(*relay);
  if (auto started = impl->start_camera(); !started) {
    return unexpected(started.error());
  }
  return std::unique_ptr<GigeSimulator>(new GigeSimulator(std::move(impl)));
}

expected<void, Error> GigeSimulator::restart() {
  return impl_->start_camera();
}

bool GigeSimulator::pulse() noexcept {
  // The fake camera's values (its GenICam XML): TriggerMode Off 0 / On 1, TriggerSource
  // Line0 0 / Software 1; the FrameStart selector's registers.
  constexpr guint32 kOn = 1;
  constexpr guint32 kLine0 = 0;
  constexpr guint32 kSoftware = 1;
  ArvGvFakeCamera* c = impl_->camera.load();
  if (c == nullptr) {
    return false;
  }
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(c);
  guint32 mode = 0;
  guint32 source = 0;
  guint32 pending = 0;
  arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_MODE, &mode);
  arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOURCE, &source);
  arv_fake_camera_read_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOFTWARE, &pending);
  if (mode != kOn || (source != kLine0 && source != kSoftware) || pending != 0) {
    return false;
  }
  if (source == kLine0) {
    arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOURCE, kSoftware);
  }
  arv_fake_camera_write_register(fake, ARV_FAKE_CAMERA_REGISTER_TRIGGER_SOFTWARE, 1);
  return true;
}

std::vector<GvcpWrite> GigeSimulator::control_writes() const {
  return impl_->relay->writes();
}

GigeSimulator::GigeSimulator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GigeSimulator::~GigeSimulator() = default;

const std::string& GigeSimulator::device_address() const noexcept {
  return impl_->options.device_address;
}

GigeSimulatorStats GigeSimulator::stats() const noexcept {
  GigeSimulatorStats s;
  s.frames = impl_->frames.load();
  impl_->relay->add_to(s);
  return s;
}

}  // namespace lfr::hal
