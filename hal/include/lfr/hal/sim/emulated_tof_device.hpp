#pragma once
// A USB time-of-flight camera emulated with umockdev: a device node with our descriptors
// (VID 1209, PID 7f10, one interface, bulk IN 0x81), whose usbdevfs ioctls are answered here,
// so that libusb and the backend above it (UsbTofCamera) run their real code paths. Each
// reaped bulk IN URB carries one raw frame from the ToF simulator (a plane at 1.2 m, or what a
// scene fills in), paced at `period` or, triggered, one per edge on its trigger input with
// the edge's id in the frame's header; faults on demand: truncated, corrupted, wrong magic,
// sequence numbers skipped, unplugged (pending URBs fail with -ESHUTDOWN, every later ioctl with
// ENODEV, a "remove" uevent) and plugged back.
//
// The process must run with umockdev's preload library (umockdev-wrapper, or
// LD_PRELOAD=libumockdev-preload.so.0), which lets it answer the emulated node's ioctls;
// without it, or in a build without umockdev (LFR_WITH_UMOCKDEV=OFF), create() says
// backend_unavailable.
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>

#include "lfr/hal/error.hpp"
#include "lfr/hal/sim/tof_simulator.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

// What the sensor sees at the exposure that answers `trigger_id` (0: free-running): each
// pixel's distance along its ray in metres (0: nothing within range) and its reflectance,
// sensor-sized. Called on umockdev's handler thread.
using TofSceneFill = void (*)(void* context, std::uint32_t trigger_id, std::span<float> distance_m,
                              std::span<float> reflectance);

struct EmulatedTofOptions {
  // The least time between two frames (exposure and readout); free-running, the frame period.
  std::chrono::microseconds period{2000};
  bool triggered = false;        // one frame per trigger() edge, else free-running
  TofSceneFill scene = nullptr;  // null: a plane at 1.2 m of reflectance 0.7
  void* scene_context = nullptr;
  TofSensorModel model;  // the sensor (its exposure: amplitude_at_1m)
  // Shortens each frame's exposure (never lengthens it) so that its brightest return stays
  // below saturation, as a ToF camera's auto-exposure does (a 12-bit sample at an exposure
  // for 6 m saturates on a surface at 0.5 m).
  bool auto_exposure = false;
  std::uint64_t seed = 11;  // of the sensor's noise
};

class EmulatedTofDevice {
 public:
  // Edges a triggered device holds before it sends their frames (a further edge is ignored).
  static constexpr std::size_t kPendingEdges = 4;

  [[nodiscard]] static expected<EmulatedTofDevice, Error> create(
      std::uint16_t width, std::uint16_t height,
      std::chrono::microseconds period = std::chrono::microseconds(2000));
  [[nodiscard]] static expected<EmulatedTofDevice, Error> create(std::uint16_t width,
                                                                 std::uint16_t height,
                                                                 const EmulatedTofOptions& options);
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
  // An edge on the trigger input of a triggered device, with the trigger's id (carried in
  // the header of the frame it exposes). False when the device ignores it: free-running,
  // unplugged, or kPendingEdges edges still waiting to be sent.
  bool trigger(std::uint32_t trigger_id);

  [[nodiscard]] std::uint64_t frames_sent() const;

 private:
  struct Impl;
  explicit EmulatedTofDevice(std::unique_ptr<Impl> impl) noexcept;
  std::unique_ptr<Impl> impl_;  // stable: umockdev's handler keeps a pointer to it
};

}  // namespace lfr::hal
