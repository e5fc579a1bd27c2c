#include "emulated_tof_device.hpp"

#include <linux/usbdevice_fs.h>
#include <sys/ioctl.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace lfr::testing {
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

EmulatedTofDevice::EmulatedTofDevice(std::uint16_t width, std::uint16_t height,
                                     std::chrono::microseconds period)
    : simulator_(lfr::hal::TofSimulator::create({}, width, height, 11).value()),
      distance_(std::size_t{width} * height, 1.2f),
      reflectance_(std::size_t{width} * height, 0.7f),
      frame_(simulator_.frame_bytes()),
      period_(period) {
  testbed_ = umockdev_testbed_new();
  handler_ = umockdev_ioctl_base_new();
  g_signal_connect(handler_, "handle-ioctl", G_CALLBACK(&EmulatedTofDevice::on_ioctl), this);
  if (!umockdev_testbed_attach_ioctl(testbed_, kNode, handler_, nullptr) ||
      umockdev_testbed_add_from_string(testbed_, kDevice, nullptr) == FALSE) {
    throw std::runtime_error("umockdev: cannot emulate the device (run under umockdev-wrapper)");
  }
}

EmulatedTofDevice::~EmulatedTofDevice() {
  {
    const std::lock_guard lock(mutex_);
    for (auto* list : {&flying_, &discarded_}) {
      for (UMockdevIoctlData* d : *list) {
        umockdev_ioctl_data_unref(d);
      }
      list->clear();
    }
  }
  g_object_unref(handler_);
  g_object_unref(testbed_);
}

void EmulatedTofDevice::set(bool& flag) {
  const std::lock_guard lock(mutex_);
  flag = true;
}

void EmulatedTofDevice::skip_sequences(std::uint32_t n) {
  const std::lock_guard lock(mutex_);
  sequence_ += n;
}

void EmulatedTofDevice::unplug() {
  {
    const std::lock_guard lock(mutex_);
    unplugged_ = true;
  }
  umockdev_testbed_uevent(testbed_, kSysPath, "remove");
}

void EmulatedTofDevice::plug() {
  {
    const std::lock_guard lock(mutex_);
    unplugged_ = false;
  }
  umockdev_testbed_uevent(testbed_, kSysPath, "add");
}

std::size_t EmulatedTofDevice::next_frame(std::uint8_t* out, std::size_t capacity) {
  lfr::hal::TofFrameHeader stamp;
  stamp.sequence = sequence_++;
  stamp.device_time_ns = std::uint64_t{stamp.sequence} * 33'000'000;
  const auto n = simulator_.synthesise(distance_, reflectance_, stamp, frame_);
  std::size_t bytes = n ? *n : 0;
  bytes = std::min(bytes, capacity);
  std::memcpy(out, frame_.data(), bytes);
  if (fault_truncate_) {
    bytes /= 2;
    fault_truncate_ = false;
  }
  if (fault_corrupt_ && bytes > 100) {
    out[100] ^= 0x01;  // inside the payload: its CRC no longer matches
    fault_corrupt_ = false;
  }
  if (fault_magic_ && bytes > 0) {
    out[0] ^= 0xff;
    fault_magic_ = false;
  }
  sent_.fetch_add(1);
  return bytes;
}

void EmulatedTofDevice::reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg,
                             UMockdevIoctlData* urb) {
  UMockdevIoctlData* ptr = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), nullptr);
  umockdev_ioctl_data_set_ptr(ptr, 0, urb);
  umockdev_ioctl_data_unref(ptr);
  umockdev_ioctl_data_unref(urb);
  umockdev_ioctl_client_complete(client, 0, 0);
}

gboolean EmulatedTofDevice::on_ioctl(UMockdevIoctlBase* /*handler*/, UMockdevIoctlClient* client,
                                     gpointer self) {
  return static_cast<EmulatedTofDevice*>(self)->handle(client);
}

gboolean EmulatedTofDevice::handle(UMockdevIoctlClient* client) {
  const gulong request = umockdev_ioctl_client_get_request(client);
  UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
  const std::lock_guard lock(mutex_);
  const bool reaping = request == USBDEVFS_REAPURB || request == USBDEVFS_REAPURBNDELAY;
  if (reaping && !discarded_.empty()) {
    UMockdevIoctlData* urb = discarded_.front();
    discarded_.erase(discarded_.begin());
    reap(client, arg, urb);
    return TRUE;
  }
  if (unplugged_) {
    // What the kernel does when the device goes: the URBs in flight come back with
    // -ESHUTDOWN, then every call fails with ENODEV.
    if (reaping && !flying_.empty()) {
      UMockdevIoctlData* urb_data = flying_.front();
      flying_.erase(flying_.begin());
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
      flying_.push_back(urb_data);
      umockdev_ioctl_client_complete(client, 0, 0);
      return TRUE;
    }
    case USBDEVFS_REAPURB:
    case USBDEVFS_REAPURBNDELAY: {
      const auto now = std::chrono::steady_clock::now();
      if (flying_.empty() || now < next_due_) {
        umockdev_ioctl_client_complete(client, -1, EAGAIN);
        return TRUE;
      }
      next_due_ = now + period_;
      UMockdevIoctlData* urb_data = flying_.front();
      flying_.erase(flying_.begin());
      auto* urb = reinterpret_cast<usbdevfs_urb*>(urb_data->data);
      // The URB's buffer through umockdev (a local copy it writes back when the call
      // completes), not through the pointer: the address space is shared, but only this way
      // does ThreadSanitizer see the hand-over.
      UMockdevIoctlData* buffer =
          umockdev_ioctl_data_resolve(urb_data, G_STRUCT_OFFSET(usbdevfs_urb, buffer),
                                      static_cast<gsize>(urb->buffer_length), nullptr);
      urb->actual_length =
          buffer == nullptr ? 0 : static_cast<int>(next_frame(buffer->data, buffer->data_len));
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
      for (auto it = flying_.begin(); it != flying_.end(); ++it) {
        if ((*it)->client_addr == address) {
          auto* urb = reinterpret_cast<usbdevfs_urb*>((*it)->data);
          urb->status = -ENOENT;
          urb->actual_length = 0;
          discarded_.push_back(*it);
          flying_.erase(it);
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

}  // namespace lfr::testing
