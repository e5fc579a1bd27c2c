#pragma once
// The HIL's colour camera over GigE Vision (scenario `[camera] transport = "gige"`): Aravis's
// fake camera, behind the simulator's lossy relay that answers resend requests, shows the
// scene — each frame rendered on the fake camera's thread when it exposes, at the scenario
// time of that moment — and the real GigeCamera backend receives it over loopback, packet
// loss, resends, reconnects and all. The frame's index is written into its first bytes (a
// burned-in tag, as HIL rigs stamp a timecode) so that the host side finds what was shown —
// the truth, and the registered depth the ToF camera would have seen — and the bytes under
// the tag are restored before the frame goes on. A trigger thread plays the host's GPIO
// output: an edge each frame period on the camera's Line0 (the camera runs triggered, as on
// the vehicle; the simulator is the wire), and each exposure is a strobe back on the host's
// line: the backend stamps the frame's trigger id from it, and the tag checks it against
// the edge the exposure answered.
//
// Real time only: Aravis's threads run on the steady clock.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "lfr/hal/core/camera.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::tools {

// What the camera showed at one exposure.
struct ShownFrame {
  std::uint64_t index = 0;
  double t_s = 0.0;      // scenario time of the exposure
  int truth_class = -1;  // -1: nothing in view
  lf::Pose truth;
  std::vector<float> depth;  // what the ToF camera saw, registered to the colour image
};

// Renders the scene at scenario time t_s into `rgb` (camera size) and fills in the truth and
// depth of `shown` (whose depth is camera size already). Called on the fake camera's thread.
using SceneRender =
    std::function<void(double t_s, std::uint64_t index, std::span<std::uint8_t> rgb, ShownFrame&)>;

// Renders what the ToF camera sees at scenario time t_s: each pixel's distance along its ray
// (0: nothing) and reflectance, ToF-sized. Called on umockdev's handler thread.
using TofRender =
    std::function<void(double t_s, std::span<float> distance_m, std::span<float> reflectance)>;

// The depth over the USB path (camera.tof = "usb"): the ToF camera emulated with umockdev
// (the process runs with its preload library), triggered by the same edges as the colour
// camera, received by hal::UsbTofCamera and paired with the colour frames by trigger id and
// registered into them by hal::RgbzAssembler.
struct GigeSceneTof {
  TofRender render;  // null: no ToF camera (the depth is the rig's, registered)
  lf::Intrinsics camera;
  float baseline_m = 0.0f;  // the ToF camera this far left (-x) of the colour camera
};

struct GigeSceneOptions {
  lf::Intrinsics camera;
  double frame_rate_hz = 30.0;
  double packet_loss = 0.0;
  double trigger_loss = 0.0;  // edges of the trigger the camera's line loses
  std::uint64_t seed = 1;
  GigeSceneTof tof;
};

struct GigeSceneStats {
  std::uint64_t edges = 0;               // trigger edges fired, one a frame period
  std::uint64_t edges_lost = 0;          // of those, lost on the line (trigger_loss)
  std::uint64_t edges_refused = 0;       // no camera to take them (unplugged) or still busy
  std::uint64_t shown = 0;               // exposures (frames the fake camera filled)
  std::uint64_t popped = 0;              // frames the host took from the camera
  std::uint64_t trigger_mismatches = 0;  // a frame whose trigger id was not its exposure's
  std::uint64_t untagged = 0;            // a frame whose tag named no recent exposure
};

// The ToF camera's and the pairing's books (camera.tof = "usb").
struct GigeSceneTofStats {
  std::uint64_t sent = 0;             // frames the emulated device sent
  std::uint64_t received = 0;         // by the USB backend
  std::uint64_t dropped = 0;          // by it, every reason
  std::uint64_t pairs = 0;            // RGBz pairs made (by trigger id)
  std::uint64_t pairs_by_time = 0;    // of those, by time (a frame without a trigger id)
  std::uint64_t colour_unpaired = 0;  // colour frames without a depth partner
  std::uint64_t depth_unpaired = 0;
  std::uint64_t pairs_dropped = 0;  // made, but not popped (the consumer behind; stopped)
};

class GigeScene {
 public:
  // Starts the simulated camera and the host camera streaming; the reason when it cannot
  // (no Aravis in this build, the loopback addresses taken).
  static expected<std::unique_ptr<GigeScene>, std::string> create(const GigeSceneOptions& options,
                                                                  SceneRender render,
                                                                  const Clock& clock, Timestamp t0);
  ~GigeScene();
  GigeScene(const GigeScene&) = delete;
  GigeScene& operator=(const GigeScene&) = delete;

  // The camera plugged in or not (gone: the simulator destroyed; back: made again on the same
  // addresses, and the host camera reconnects by itself).
  expected<void, std::string> plug(bool present);
  // The next frame within `timeout`: its colour, tag bytes restored, into `rgb` and what was
  // shown into `shown` (its depth the ToF camera's, registered, with camera.tof = "usb");
  // false when none came (or its tag named no exposure, counted).
  bool next(Duration timeout, std::span<std::uint8_t> rgb, ShownFrame& shown, hal::FrameInfo& info);
  // Stops the host camera (frames it still queues are released, completed but not popped).
  void stop();

  [[nodiscard]] GigeSceneStats stats() const;
  [[nodiscard]] const hal::CameraStats& camera_stats() const;
  // Zero without the ToF camera; read once stopped.
  [[nodiscard]] GigeSceneTofStats tof_stats() const;
  // Colour frames completed but not handed over, by reason: still queued at the stop, and
  // with the ToF camera those left without a depth partner or in pairs never popped.
  [[nodiscard]] std::uint64_t colour_dropped_for(hal::DropReason reason) const;

  struct Impl;

 private:
  explicit GigeScene(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfr::tools
