#pragma once
// The GigE Vision backend (Aravis 0.8): a Camera whose frames arrive by GVSP into buffers of
// a pool allocated at configure(), pushed to Aravis once and recycled as the consumer
// releases them. Packet resend is on; every buffer Aravis hands back ends completed or as a
// drop with its reason (ArvBufferStatus mapped in gige_status.hpp), and frames missing
// between two block ids count as sequence gaps (or pool_exhausted when Aravis had no free
// buffer for them). A supervisor thread reads the stream statistics, and when the device
// stops answering (no frames, and its control channel silent) closes it and opens it again
// with backoff, resuming the stream without the consumer doing anything.
//
// Aravis allocates inside its own threads (GLib); this code allocates nothing after start().

#include <chrono>
#include <memory>
#include <string>

#include "lfr/hal/core/camera.hpp"
#include "lfr/hal/gpio/strobe_stamps.hpp"
#include "lfr/platform/clock.hpp"

namespace lfr::hal {

struct GigeCameraOptions {
  // The device. With interface_address given: an IPv4 address (opened directly), or a serial
  // number or user-defined name, found by our own GVCP discovery from interface_address to
  // discovery_address, again at every reconnect (a device may come back with another
  // address). Without: anything arv_open_device accepts ("<vendor>-<serial>", a serial, an
  // address), through Aravis's discovery on every interface.
  std::string device;
  std::string interface_address;  // the host's address on the camera's network
  // Where a discovery goes: empty for the broadcast address of interface_address's network;
  // one device's address for a unicast discovery (a routed network, or the simulated rig).
  std::string discovery_address;
  std::chrono::milliseconds reconnect_backoff_min{50};
  std::chrono::milliseconds reconnect_backoff_max{400};
  // The camera's input that TriggerMode::hardware selects (GenICam TriggerSource): where the
  // host's trigger output is wired.
  std::string trigger_line = "Line1";
  // Lost when no buffer arrived for this long (and not fewer than 10 frame periods) and a
  // register read fails.
  std::chrono::milliseconds watchdog{300};
  // How Aravis receives the stream: true lets it use a packet socket (a ring buffer filled by
  // the kernel; needs CAP_NET_RAW, else it falls back by itself), false always takes the
  // standard UDP socket. Both behave the same to the consumer.
  bool packet_socket = true;
  const Clock* clock = nullptr;  // host timestamps; null: the steady clock
  // GVSP carries no trigger id: with this, each frame takes the id of the strobe of this
  // camera's line that answered it (recorded there by the thread that waits on the trigger,
  // read on the clock above), the strobes of frames lost between two block ids passed over.
  // Null: trigger_id stays 0. Not owned; outlives the camera.
  StrobeStamps* strobes = nullptr;
};

class GigeCamera final : public Camera {
 public:
  // Fails with backend_unavailable when lfr was built without Aravis.
  static expected<std::unique_ptr<GigeCamera>, Error> create(const GigeCameraOptions& options);
  ~GigeCamera() override;

  expected<void, Error> acquire() override;
  expected<void, Error> configure(const CameraConfig& config) override;
  expected<void, Error> start() override;
  expected<Frame, Error> pop(Duration timeout) override;
  expected<void, Error> release_frame(const Frame& frame) override;
  expected<void, Error> stop() override;
  expected<void, Error> release() override;
  [[nodiscard]] CameraState state() const noexcept override;
  [[nodiscard]] const CameraStats& stats() const noexcept override;

  struct Impl;

 private:
  explicit GigeCamera(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfr::hal
