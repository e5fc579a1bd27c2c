#include "lfr/hal/gige_simulator.hpp"

#include <arv.h>

#include <atomic>

#include "gige_pixel_format.hpp"
#include "gvsp_relay.hpp"
#include "lfr/hal/test_pattern.hpp"

namespace lfr::hal {

struct GigeSimulator::Impl {
  GigeSimulatorOptions options;
  std::unique_ptr<detail::GvspRelay> relay;
  ArvGvFakeCamera* camera = nullptr;
  std::atomic<std::uint64_t> frames{0};

  ~Impl() {
    if (camera != nullptr) {
      g_object_unref(camera);  // stops its threads
    }
  }
};

namespace {

void fill(ArvBuffer* buffer, void* context, guint32 /*exposure_us*/, guint32 /*gain*/,
          ArvPixelFormat arv_format) {
  auto& impl = *static_cast<GigeSimulator::Impl*>(context);
  const auto format = detail::from_arv_pixel_format(arv_format);
  ArvFakeCamera* fake = arv_gv_fake_camera_get_fake_camera(impl.camera);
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
  impl->camera = arv_gv_fake_camera_new(o.camera_address.c_str(), o.serial.c_str());
  if (impl->camera == nullptr || !arv_gv_fake_camera_is_running(impl->camera)) {
    return unexpected(Error::io_error);  // the address is not local, or its port is taken
  }
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(impl->camera), fill,
                                   impl.get());
  return std::unique_ptr<GigeSimulator>(new GigeSimulator(std::move(impl)));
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
