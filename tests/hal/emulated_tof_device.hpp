#pragma once
// A USB time-of-flight camera emulated with umockdev (run under umockdev-wrapper): a device
// node with our descriptors (VID 1209, PID 7f10, one interface, bulk IN 0x81), whose usbdevfs
// ioctls are answered here, so that libusb and the backend above it run their real code
// paths. Each reaped bulk IN URB carries one raw frame from the ToF simulator (a plane at
// 1.2 m), paced at `period`; faults on demand: truncated, corrupted, wrong magic, sequence
// numbers skipped, unplugged (pending URBs fail with -ESHUTDOWN, every later ioctl with
// ENODEV, a "remove" uevent) and plugged back.
#include <umockdev.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <vector>

#include "lfr/hal/tof_simulator.hpp"

namespace lfr::testing {

class EmulatedTofDevice {
 public:
  EmulatedTofDevice(std::uint16_t width, std::uint16_t height,
                    std::chrono::microseconds period = std::chrono::microseconds(2000));
  EmulatedTofDevice(const EmulatedTofDevice&) = delete;
  EmulatedTofDevice& operator=(const EmulatedTofDevice&) = delete;
  ~EmulatedTofDevice();

  void truncate_next() { set(fault_truncate_); }
  void corrupt_next() { set(fault_corrupt_); }
  void wrong_magic_next() { set(fault_magic_); }
  void skip_sequences(std::uint32_t n);
  void unplug();
  void plug();

  [[nodiscard]] std::uint64_t frames_sent() const { return sent_.load(); }

 private:
  static gboolean on_ioctl(UMockdevIoctlBase* handler, UMockdevIoctlClient* client, gpointer self);
  gboolean handle(UMockdevIoctlClient* client);
  void set(bool& flag);
  // The next frame's bytes into `out` (its length), applying and clearing any fault.
  std::size_t next_frame(std::uint8_t* out, std::size_t capacity);
  // Completes a reap with this URB.
  static void reap(UMockdevIoctlClient* client, UMockdevIoctlData* arg, UMockdevIoctlData* urb);

  UMockdevTestbed* testbed_ = nullptr;
  UMockdevIoctlBase* handler_ = nullptr;
  std::mutex mutex_;  // the handler thread against the test's
  std::vector<UMockdevIoctlData*> flying_;
  std::vector<UMockdevIoctlData*> discarded_;  // cancelled, to be reaped with -ENOENT
  lfr::hal::TofSimulator simulator_;
  std::vector<float> distance_;
  std::vector<float> reflectance_;
  std::vector<std::uint8_t> frame_;
  std::uint32_t sequence_ = 1;
  bool fault_truncate_ = false;
  bool fault_corrupt_ = false;
  bool fault_magic_ = false;
  bool unplugged_ = false;
  std::chrono::microseconds period_;
  std::chrono::steady_clock::time_point next_due_{};
  std::atomic<std::uint64_t> sent_{0};
};

}  // namespace lfr::testing
