#pragma once
// The time-of-flight camera on USB (libusb 1.0): one raw frame (tof_frame.hpp) per bulk IN
// transfer, several transfers kept in flight, each resubmitted as soon as it completes. Every
// completed transfer goes through a TofStream (parse, sequence check, decode into a pooled
// buffer) and becomes a frame or a drop with its reason; a failed transfer is an incomplete
// one. When the device goes (LIBUSB_ERROR_NO_DEVICE / LIBUSB_TRANSFER_NO_DEVICE) the event
// thread closes it and opens it again, with backoff, once it is back; the stream then starts
// its sequence afresh.
//
// Frames are depth images (PixelFormat::depth_m32f, z in metres); images() gives a frame's
// amplitude and intensity too. The sensor's size is the decoder's: configure() must ask for
// it. Transfers and buffers are allocated at configure(); nothing of ours allocates while
// streaming (libusb's own event handling does not allocate per transfer either).

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>

#include "lfr/hal/core/camera.hpp"
#include "lfr/hal/tof/tof_decoder.hpp"

namespace lfr::hal {

struct UsbTofOptions {
  std::uint16_t vendor_id = 0x1209;  // pid.codes' test range: the simulated device's
  std::uint16_t product_id = 0x7f10;
  std::uint8_t interface_number = 0;
  std::uint8_t endpoint = 0x81;  // bulk IN
  std::size_t transfers = 4;     // in flight at once
  std::chrono::milliseconds transfer_timeout{1000};
  TofDecoderConfig decoder;  // the sensor: size, intrinsics, thresholds
  std::chrono::milliseconds reconnect_backoff_min{20};
  std::chrono::milliseconds reconnect_backoff_max{320};
  const Clock* clock = nullptr;  // host timestamps; null: the steady clock
};

struct TofFrameImages {
  std::span<const float> depth_m;
  std::span<const float> amplitude;
  std::span<const float> intensity;
};

class UsbTofCamera final : public Camera {
 public:
  // backend_unavailable when built without libusb; invalid_configuration for a bad decoder.
  static expected<std::unique_ptr<UsbTofCamera>, Error> create(const UsbTofOptions& options);
  ~UsbTofCamera() override;

  expected<void, Error> acquire() override;
  expected<void, Error> configure(const CameraConfig& config) override;
  expected<void, Error> start() override;
  expected<Frame, Error> pop(Duration timeout) override;
  expected<void, Error> release_frame(const Frame& frame) override;
  expected<void, Error> stop() override;
  expected<void, Error> release() override;
  [[nodiscard]] CameraState state() const noexcept override;
  [[nodiscard]] const CameraStats& stats() const noexcept override;

  // The three images of a delivered frame (valid until it is released).
  [[nodiscard]] TofFrameImages images(const Frame& frame) const noexcept;

  struct Impl;

 private:
  explicit UsbTofCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfr::hal
