#pragma once
// A hardware-in-the-loop scenario (lfr hil --scenario FILE): which objects, where they are
// over time, the camera, the pipeline and recogniser settings, the faults, and the thresholds
// the run must meet. TOML, untrusted like every file lfr reads: every key known and checked,
// errors as one line naming the file, the line and the key. See scenarios/*.toml.
//
//   name = "nominal"
//   duration_s = 10.0             # of scenario time; frames = duration x frame rate
//   seed = 1                      # of the faults and the depth noise
//   repeat_s = 0.0                # > 0: the trajectory starts again every repeat_s seconds
//   mode = "realtime"             # or "simulated": the default when --realtime/--simulated-time
//                                 # is not given
//   [objects]
//   models = ["duck", "spot", "cup"]   # sub-folders (or files) under --models
//   symmetric = ["cup"]           # scored by ADD-S
//   cameras = 642                 # their light fields (cached)
//   resolution = 256
//   views = 162                   # training views per object (the database, cached)
//   [camera]                      # as in the onboard configuration
//   width = 640 ... cy = 239.5
//   depth = true                  # the ToF depth, registered to the colour image
//   noise = true                  # ToF-like depth noise
//   transport = "direct"          # frames handed to the pipeline; "gige": the colour frames
//                                 # through Aravis's fake camera and the GigE backend over
//                                 # loopback, triggered (real time only)
//   tof = "rig"                   # the depth: "rig", rendered registered to the colour image;
//                                 # "usb" (transport gige): the ToF camera emulated on the USB
//                                 # path (umockdev), triggered by the same edges, half the
//                                 # colour size, paired and registered by hal::RgbzAssembler
//   tof_baseline_m = 0.02         # tof usb: the ToF camera this far left of the colour one
//   [pipeline]                    # as in the onboard configuration (frame_rate_hz, workers, ...)
//   [recogniser]                  # likewise
//   [[trajectory]]                # one object in view from from_s to to_s, moving from start
//   object = "duck"               # to end: [x, y, z] of its centre in the camera (metres) and
//   from_s = 0.0                  # a rotation vector [rx, ry, rz] (degrees); segments do not
//   to_s = 3.3                    # overlap; outside them the view is empty
//   start = [0.0, 0.0, 0.6, 0.0, 0.0, 0.0]
//   end = [0.05, 0.0, 0.6, 0.0, 60.0, 0.0]
//   [faults]
//   packet_loss = 0.0             # transport gige: GVSP packets lost (the backend asks for
//                                 # resends; frames it cannot complete are dropped)
//   frame_loss = 0.0              # transport direct: frames lost in transfer
//   trigger_loss = 0.0            # trigger pulses missed (no frame at all)
//   disconnects = [[2.0, 4.0]]    # the camera gone from .. to (seconds)
//   timestamp_jumps = [[5.0, -0.5]]  # from at_s on, capture times off by (seconds)
//   busy_threads = 0              # competing threads spinning from busy_from_s to busy_to_s
//   busy_from_s = 0.0
//   busy_to_s = 1e9
//   [thresholds]                  # each optional; the run fails when one is not met
//   class_accuracy = 0.99
//   add_01d = 0.95
//   deadline_misses = 0
//   ms_p99 = 50.0
//   resume_within_s = 2.0         # first result after each disconnect ends
//   rss_growth_mb = 16.0          # resident memory added after the warm-up (a tenth)
//   conserved = true              # always checked

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"
#include "lfr/recog/pose/recogniser.hpp"

namespace lfr::tools {

struct TrajectorySegment {
  std::string object;
  double from_s = 0.0;
  double to_s = 0.0;
  std::array<double, 6> start{};  // x, y, z (m), rotation vector (deg)
  std::array<double, 6> end{};
};

struct TimeInterval {
  double from_s = 0.0;
  double to_s = 0.0;
};

struct TimestampJump {
  double at_s = 0.0;
  double by_s = 0.0;
};

struct HilFaults {
  double packet_loss = 0.0;  // GVSP packets lost (resends too), over transport gige
  double frame_loss = 0.0;
  double trigger_loss = 0.0;
  std::vector<TimeInterval> disconnects;
  std::vector<TimestampJump> timestamp_jumps;
  std::size_t busy_threads = 0;
  TimeInterval busy{0.0, 1e9};
};

struct HilThresholds {
  std::optional<double> class_accuracy;
  std::optional<double> add_01d;
  std::optional<std::uint64_t> deadline_misses;
  std::optional<double> ms_p99;
  std::optional<double> resume_within_s;
  // Resident memory the run may add after its warm-up (the first tenth of its frames).
  std::optional<double> rss_growth_mb;
};

struct Scenario {
  std::string name;
  double duration_s = 10.0;
  double repeat_s = 0.0;
  std::uint64_t seed = 1;
  bool realtime = true;
  bool gige = false;  // camera.transport: the colour frames over the simulated GigE camera
  std::vector<std::string> models;
  std::vector<std::string> symmetric;
  std::uint32_t cameras = 642;
  std::uint32_t resolution = 256;
  std::uint32_t views = 162;
  lf::Intrinsics camera{525.0f, 525.0f, 319.5f, 239.5f, 640, 480};
  bool depth = true;
  bool noise = true;
  bool tof_usb = false;  // camera.tof = "usb": the depth over the emulated USB ToF camera
  float tof_baseline_m = 0.02f;
  recog::PipelineConfig pipeline;
  recog::RecogniserConfig recogniser;
  std::vector<TrajectorySegment> trajectory;
  HilFaults faults;
  HilThresholds thresholds;
};

expected<Scenario, std::string> parse_scenario(std::string_view text, std::string_view source);

// The ToF camera of camera.tof = "usb": half the colour camera's size, the same field of view.
[[nodiscard]] lf::Intrinsics tof_camera(const Scenario& sc) noexcept;
expected<Scenario, std::string> load_scenario(const std::string& path);

}  // namespace lfr::tools
