#pragma once
// A USB time-of-flight camera emulated with umockdev: a device node with our descriptors
// (VID 1209, PID 7f10, one interface, bulk IN 0x81), whose usbdevfs ioctls are answered here,
// so that libusb and the backend above it (UsbTofCamera) run their real code paths. Each
// reaped bulk IN URB carries one raw frame from the ToF simulator (a plane at 1.2 m), paced at
// `period`; faults on demand: truncated, corrupted, wrong magic, sequence numbers skipped,
// unplugged (pending URBs fail with -ESHUTDOWN, every later ioctl with ENODEV, a "remove"
// uevent) and plugged back.
//
// The process must run with umockdev's preload library (umockdev-wrapper, or
// LD_PRELOAD=libumockdev-preload.so.0), which lets it answer the emulated node's ioctls;
// without it, or in a build without umockdev (LFR_WITH_UMOCKDEV=OFF), create() says
// backend_unavailable.
#include <chrono>
#include <cstdint>
#include <memory>

#include "lfr/hal/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

class EmulatedTofDevice {
 public:
  [[nodiscard]] static expected<EmulatedTofDevice, Error> create(
      std::uint16_t width, std::uint16_t height,
      std::chrono::microseconds period = std::chrono::microseconds(2000));
  EmulatedTofDevice(EmulatedTofDevice&&) noexcept;
  EmulatedTofDevice& operator=(EmulatedTofDevice&&) noexcept;
  ~EmulatedTofDevice();

  // Faults on the next frame sent.
  void truncate_next();
  void corrupt_next();
  void wrong_magic_next();
  // The next frame's sequence number n further on (a gap of n frames).
  void skip_sequences(std::uint32_t n);
  void unplug();
  void plug();

  [[nodiscard]] std::uint64_t frames_sent() const;

 private:
  struct Impl;
  explicit EmulatedTofDevice(std::unique_ptr<Impl> impl) noexcept;
  std::unique_ptr<Impl> impl_;  // stable: umockdev's handler keeps a pointer to it
};

}  // namespace lfr::hal
