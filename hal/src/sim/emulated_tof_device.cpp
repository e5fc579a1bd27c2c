#include "lfr/hal/sim/emulated_tof_device.hpp"

#include <umockdev.h>

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <vector>

#include "lfr/hal/sim/tof_simulator.hpp"

namespace lfr::hal {
namespace {

constexpr const char* kNode = "/dev/bus/usb/001/002";
constexpr const char* kSysPath = "/sys/devices/usb1/1-1";

// Device (18 bytes), configuration (9), interface (9, two endpoints), bulk IN 0x81 and bulk OUT
// 0x02 (7 each), as the kernel's sysfs "descriptors" file holds them.
constexpr const char* kDevice =
    "P: /devices/usb1/1-1\n"
    "N: bus/usb/001/002\n"
    "E: SUBSYSTEM=usb\n"
    "E: DRIVER=usb\n"
    "E: BUSNUM=001\n"
    "E: DEVNUM=002\n"
    "E: DEVNAME=/dev/bus/usb/001/002\n"
    "E: DEVTYPE=usb_device\n"
    "A: bConfigurationValue=1\\n\n"
    "A: busnum=1\\n\n"
    "A: devnum=2\\n\n"
    "A: speed=480\\n\n"
    "H: descriptors=12010002ff0000400912107f000101020301"
    "0902200001010080fa"
    "090400000203ff0000"
    "07058102000200"
    "07050202000200\n";

}  // namespace

struct EmulatedTofDevice::Impl {
  Impl(TofSimulator sim, std::uint16_t width, std::uint16_t height, const EmulatedTofOptions& o)
      : options(o),
        simulator(std::move(sim)),
        distance(std::size_t{width} * height, 1.2f),
        reflectance(std::size_t{width} * height, 0.7f),
        frame(simulator.frame_bytes()),
        period(o.period) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl();

  static gboolean on_ioctl(UMockdevIoctlBase* handler, UMockdevIoctlClient* client, gpointer self);
  gboolean handle(UMockdevIoctlClient* client);
  void set(bool& flag);
  // The next frame's bytes into `out` (its length), applying and clearing any fault.
  std::size_t next_frame(std::uint8_t* out, std::size_t capacity);
  // Completes a reap with this URB.
  static void reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg, UMockdevIoctlData* urb);

  EmulatedTofOptions options;
  UMockdevTestbed* testbed = nullptr;
  UMockdevIoctlBase* handler = nullptr;
  std::mutex mutex;              // umockdev's handler thread against the caller's
  std::condition_variable edge;  // a trigger() came
  std::vector<UMockdevIoctlData*> flying;
  std::vector<UMockdevIoctlData*> discarded;  // cancelled, to be reaped with -ENOENT
  TofSimulator simulator;
  std::vector<float> distance;
  std::vector<float> reflectance;
  std::vector<std::uint8_t> frame;
  std::uint32_t sequence = 1;
  // Triggered: the edges not yet answered by a frame, oldest first.
  std::array<std::uint32_t, kPendingEdges> pending{};
  std::size_t pending_head = 0;
  std::size_t pending_count = 0;
  bool fault_truncate = false;
  bool fault_corrupt = false;
  bool fault_magic = false;
  bool unplugged = false;
  std::chrono::microseconds period;
  std::chrono::steady_clock::time_point next_due{};
  std::atomic<std::uint64_t> sent{0};
};

expected<EmulatedTofDevice, Error> EmulatedTofDevice::create(
    std::uint16_t width, std::uint16_t height, std::chrono::microseconds frame_period) {
  EmulatedTofOptions o;
  o.period = frame_period;
  return create(width, height, o);
}

expected<EmulatedTofDevice, Error> EmulatedTofDevice::create(std::uint16_t width,
                                                             std::uint16_t height,
                                                             const EmulatedTofOptions& options) {
  if (options.period.count() <= 0) {
    return unexpected(Error::invalid_configuration);
  }
  auto sim = TofSimulator::create(options.model, width, height, options.seed);
  if (!sim) {
    return unexpected(sim.error());
  }
  auto impl = std::make_unique<Impl>(std::move(*sim), width, height, options);
  impl->testbed = umockdev_testbed_new();
  impl->handler = umockdev_ioctl_base_new();
  g_signal_connect(impl->handler, "handle-ioctl", G_CALLBACK(&Impl::on_ioctl), impl.get());
  // Without umockdev's preload library the node cannot be attached: nothing to emulate with.
  if (!umockdev_testbed_attach_ioctl(impl->testbed, kNode, impl->handler, nullptr) ||
      umockdev_testbed_add_from_string(impl->testbed, kDevice, nullptr) == FALSE) {
    return unexpected(Error::backend_unavailable);
  }
  return EmulatedTofDevice(std::move(impl));
}

EmulatedTofDevice::EmulatedTofDevice(std::unique_ptr<Impl> impl) noexcept
    : impl_(std::move(impl)) {}
EmulatedTofDevice::EmulatedTofDevice(EmulatedTofDevice&&) noexcept = default;
EmulatedTofDevice& EmulatedTofDevice::operator=(EmulatedTofDevice&&) noexcept = default;
EmulatedTofDevice::~EmulatedTofDevice() = default;

void EmulatedTofDevice::truncate_next() {
  impl_->set(impl_->fault_truncate);
}
void EmulatedTofDevice::corrupt_next() {
  impl_->set(impl_->fault_corrupt);
}
void EmulatedTofDevice::wrong_magic_next() {
  impl_->set(impl_->fault_magic);
}
std::uint64_t EmulatedTofDevice::frames_sent() const {
  return impl_->sent.load();
}

void EmulatedTofDevice::skip_sequences(std::uint32_t n) {
  const std::lock_guard lock(impl_->mutex);
  impl_->sequence += n;
}

void EmulatedTofDevice::unplug() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->unplugged = true;
  }
  umockdev_testbed_uevent(impl_->testbed, kSysPath, "remove");
}

void EmulatedTofDevice::plug() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->unplugged = false;
  }
  umockdev_testbed_uevent(impl_->testbed, kSysPath, "add");
}

bool EmulatedTofDevice::trigger(std::uint32_t trigger_id) {
  Impl& d = *impl_;
  const std::lock_guard lock(d.mutex);
  if (!d.options.triggered || d.unplugged || d.pending_count == kPendingEdges) {
    return false;
  }
  d.pending[(d.pending_head + d.pending_count) % kPendingEdges] = trigger_id;
  ++d.pending_count;
  d.edge.notify_all();
  return true;
}

EmulatedTofDevice::Impl::~Impl() {
  {
    const std::lock_guard lock(mutex);
    for (auto* list : {&flying, &discarded}) {
      for (UMockdevIoctlData* d : *list) {
        umockdev_ioctl_data_unref(d);
      }
      list->clear();
    }
  }
  if (handler != nullptr) {
    g_object_unref(handler);
  }
  if (testbed != nullptr) {
    g_object_unref(testbed);
  }
}

void EmulatedTofDevice::Impl::set(bool& flag) {
  const std::lock_guard lock(mutex);
  flag = true;
}

std::size_t EmulatedTofDevice::Impl::next_frame(std::uint8_t* out, std::size_t capacity) {
  TofFrameHeader stamp;
  stamp.sequence = sequence++;
  stamp.device_time_ns = std::uint64_t{stamp.sequence} * 33'000'000;
  if (options.triggered) {
    stamp.trigger_id = pending[pending_head];
    pending_head = (pending_head + 1) % kPendingEdges;
    --pending_count;
  }
  if (options.scene != nullptr) {
    options.scene(options.scene_context, stamp.trigger_id, distance, reflectance);
  }
  if (options.auto_exposure) {
    // The brightest return's peak sample, 2 A over dark and ambient, kept to 80 % of the range.
    float brightest = 0.0f;
    for (std::size_t i = 0; i < distance.size(); ++i) {
      const float d = distance[i];
      if (d > 0.0f) {
        brightest = std::max(brightest, std::clamp(reflectance[i], 0.0f, 1.0f) / (d * d));
      }
    }
    const TofSensorModel& m = simulator.model();
    const float room = 0.8f * static_cast<float>(kTofMaxSample) - m.dark;
    const float peak = 2.0f * m.amplitude_at_1m * brightest + m.ambient;
    simulator.set_exposure(peak > room ? room / peak : 1.0f);
  }
  const auto n = simulator.synthesise(distance, reflectance, stamp, frame);
  std::size_t bytes = n ? *n : 0;
  bytes = std::min(bytes, capacity);
  std::memcpy(out, frame.data(), bytes);
  if (fault_truncate) {
    bytes /= 2;
    fault_truncate = false;
  }
  if (fault_corrupt && bytes > 100) {
    out[100] ^= 0x01;  // inside the payload: its CRC no longer matches
    fault_corrupt = false;
  }
  if (fault_magic && bytes > 0) {
    out[0] ^= 0xff;
    fault_magic = false;
  }
  sent.fetch_add(1);
  return bytes;
}

void EmulatedTofDevice::Impl::reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg,
                                   UMockdevIoctlData* urb) {
  UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), nullptr);
  umockdev_ioctl_data_set_ptr(ptr, 0, urb);
  umockdev_ioctl_data_unref(ptr);
  umockdev_ioctl_data_unref(urb);
  umockdev_ioctl_client_complete(client, 0, 0);
}

gboolean EmulatedTofDevice::Impl::on_ioctl(UMockdevIoctlBase* /*handler*/,
                                           UMockdevIoctlClient* client, gpointer self) {
  return static_cast<Impl*>(self)->handle(client);
}

gboolean EmulatedTofDevice::Impl::handle(UMockdevIoctlClient* client) {
  const gulong request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  std::unique_lock lock(mutex);
  const bool reaping = request == USBDEVFS_REAPURB || request == USBDEVFS_REAPURBNDELAY;
  if (reaping && !discarded.empty()) {
    UMockdevIoctlData* urb = discarded.front();
    discarded.erase(discarded.begin());
    reap(client, arg, urb);
    return TRUE;
  }
  if (unplugged) {
    // What the kernel does when the device goes: the URBs in flight come back with
    // -ESHUTDOWN, then every call fails with ENODEV.
    if (reaping && !flying.empty()) {
      UMockdevIoctlData* urb_data = flying.front();
      flying.erase(flying.begin());
      auto* urb = reinterpret_cast<usbdevfs_urb*>(urb_data->data);
      urb->status = -ESHUTDOWN;
      urb->actual_length = 0;
      reap(client, arg, urb_data);
      return TRUE;
    }
    umockdev_ioctl_client_complete(client, -1, ENODEV);
    return TRUE;
  }
  switch (request) {
    case USBDEVFS_GET_CAPABILITIES: {
      UMockdevIoctlData* d = umockdev_ioctl_data_resolve(arg, 0, sizeof(guint32), nullptr);
      // Scatter-gather: libusb sends a whole transfer as one URB (else it splits it into
      // 16 KiB URBs, and a frame would have to be streamed across them).
      *reinterpret_cast<guint32*>(d->data) =
          USBDEVFS_CAP_BULK_SCATTER_GATHER | USBDEVFS_CAP_BULK_CONTINUATION |
          USBDEVFS_CAP_NO_PACKET_SIZE_LIM | USBDEVFS_CAP_REAP_AFTER_DISCONNECT;
      umockdev_ioctl_data_unref(d);
      umockdev_ioctl_client_complete(client, 0, 0);
      return TRUE;
    }
    case USBDEVFS_CLAIMINTERFACE:
    case USBDEVFS_RELEASEINTERFACE:
    case USBDEVFS_CLEAR_HALT:
    case USBDEVFS_RESET:
    case USBDEVFS_RESETEP:
      umockdev_ioctl_client_complete(client, 0, 0);
      return TRUE;
    case USBDEVFS_SUBMITURB: {
      UMockdevIoctlData* urb_data =
          umockdev_ioctl_data_resolve(arg, 0, sizeof(usbdevfs_urb), nullptr);
      flying.push_back(urb_data);
      umockdev_ioctl_client_complete(client, 0, 0);
      return TRUE;
    }
    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY: {
      // Nothing due: the answer waits up to a millisecond for it (an edge, or the period's
      // end). libusb reaps until it hears EAGAIN and umockdev's node always polls ready, so
      // an instant EAGAIN kept its event thread spinning, a core's worth beside the rig.
      const auto ready = [this] {
        return !flying.empty() && !unplugged && std::chrono::steady_clock::now() >= next_due &&
               (!options.triggered || pending_count > 0);
      };
      if (!ready()) {
        const auto soon = std::chrono::steady_clock::now() + std::chrono::milliseconds(1);
        // Free-running, the period's end comes with no notification: wake for it.
        const auto until = !options.triggered && next_due < soon ? next_due : soon;
        edge.wait_until(lock, until, ready);
      }
      if (!ready()) {
        // (Unplugged meanwhile: the next call hands the URBs in flight back as the kernel does.)
        umockdev_ioctl_client_complete(client, -1, EAGAIN);
        return TRUE;
      }
      const auto now = std::chrono::steady_clock::now();
      next_due = now + period;
      UMockdevIoctlData* urb_data = flying.front();
      flying.erase(flying.begin());
      auto* urb = reinterpret_cast<usbdevfs_urb*>(urb_data->data);
      // The URB's buffer through umockdev (a local copy it writes back when the call
      // completes), not through the pointer: the address space is shared, but only this way
      // does ThreadSanitizer see the hand-over.
      UMockdevIoctlData* buffer =
          umockdev_ioctl_data_resolve(urb_data, G_STRUCT_OFFSET(usbdevfs_urb, buffer),
                                      static_cast<gsize>(urb->buffer_length), nullptr);
      urb->actual_length = buffer == nullptr
                               ? 0
                               : static_cast<int>(next_frame(
                                     buffer->data, static_cast<std::size_t>(buffer->data_len)));
      urb->status = 0;
      reap(client, arg, urb_data);
      if (buffer != nullptr) {
        umockdev_ioctl_data_unref(buffer);
      }
      return TRUE;
    }
    case USBDEVFS_DISCARDURB: {
      // A cancelled URB is reaped later with -ENOENT; here: hand it back at once.
      const auto address = reinterpret_cast<gulong>(*reinterpret_cast<void**>(arg->data));
      for (auto it = flying.begin(); it != flying.end(); ++it) {
        if ((*it)->client_addr == address) {
          auto* urb = reinterpret_cast<usbdevfs_urb*>((*it)->data);
          urb->status = -ENOENT;
          urb->actual_length = 0;
          discarded.push_back(*it);
          flying.erase(it);
          umockdev_ioctl_client_complete(client, 0, 0);
          return TRUE;
        }
      }
      umockdev_ioctl_client_complete(client, -1, EINVAL);
      return TRUE;
    }
    default:
      return FALSE;
  }
}

}  // namespace lfr::hal
