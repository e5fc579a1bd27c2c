#pragma once
// Runs a HIL scenario end to end: the objects' light fields and database (cached), the onboard
// pipeline over them (recog::Onboard), and the rig that feeds it — frames of the scene
// rendered from the meshes at each frame's pose by the ground-truth rasteriser, the depth as
// a registered ToF image would be (with its noise), paced at the frame rate on the steady clock
// (real time) or in simulated time (each frame processed before the next is released, time
// running at the steady clock's pace while a frame is processed and jumping over the idle
// time between frames: deadlines bite as in real time, and a run takes only the processing
// time; frames never wait behind each other, so overload needs real time) — with the scenario's
// faults applied on the way: missed triggers, frames lost in transfer, the camera gone and
// back, capture timestamps that jump, competing busy threads. Every result is scored against
// the truth (class, ADD / ADD-S under 0.1 of the diameter, latency), every frame accounted for.
//
// Two ways for the frames to come (camera.transport): "direct", the rig hands each frame to
// the pipeline (real or simulated time, every fault above); "gige", the colour frames travel
// through Aravis's fake camera and the GigE backend over loopback, with the network's packet
// loss and resends, the camera unplugged and back, trigger ids stamped from its strobes (real
// time only; hil_gige.hpp), the camera triggered by the rig's edges; with camera.tof = "usb"
// the depth too comes over its real path, the ToF camera emulated on USB (umockdev),
// triggered by the same edges, paired and registered by hal::RgbzAssembler.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "eval_objects.hpp"
#include "hil_gige.hpp"
#include "hil_scenario.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"

namespace lfr::tools {

struct HilOptions {
  std::vector<std::string> models;      // where the scenario's model names are looked up
  std::string cache;                    // light fields and databases
  std::optional<bool> realtime;         // overrides the scenario's mode
  std::optional<std::uint64_t> frames;  // overrides duration x rate (a shortened run)
};

// One frame of the run, for --verbose and the report.
struct HilFrame {
  std::uint32_t sequence = 0;
  double t_s = 0.0;      // scenario time of its trigger
  int truth_class = -1;  // -1: nothing in view
  lf::Pose truth;
  // What became of it: "processed", or a drop reason, or "not_sent" (no frame: the camera
  // was gone, or missed the trigger).
  std::string fate;
  std::optional<recog::PipelineResult> result;
  bool class_ok = false;
  double add_d = INFINITY;  // ADD (ADD-S) over the diameter; infinite without a pose
  double ms = 0.0;          // capture to result
};

// The run's counters as they stood after a frame (about a hundred samples a run): a soak's
// evidence that nothing leaks or goes backwards.
struct HilSample {
  std::uint64_t frame = 0;  // frames triggered so far
  std::uint64_t received = 0;
  std::uint64_t processed = 0;
  std::uint64_t dropped = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t degraded = 0;
  std::size_t queue_high_water = 0;
  double rss_mb = 0.0;  // the process's resident memory
};

// Over transport gige: what the network and the backend did.
struct HilGigeStats {
  std::uint64_t missing_packets = 0;  // packets that never arrived, resends included
  std::uint64_t resend_requests = 0;
  std::uint64_t resent_packets = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t trigger_mismatches = 0;  // frames whose stamped trigger id was not their own
};

struct HilSummary {
  std::uint64_t frames_triggered = 0;  // pulses fired
  std::uint64_t not_sent = 0;          // no frame: camera gone or trigger missed
  std::uint64_t frames_received = 0;   // frames the host saw (lost in transfer included)
  std::uint64_t processed = 0;
  std::map<std::string, std::uint64_t> dropped;
  bool conserved = false;
  std::uint64_t deadline_misses = 0;
  std::uint64_t degraded = 0;
  std::uint64_t cut_short = 0;
  std::map<std::string, std::uint64_t> levels;
  double class_accuracy = 0.0;  // processed frames with an object in view
  double add_01d = 0.0;
  double empty_correct = 1.0;  // processed frames with nothing in view answered no_match
  double ms_p50 = 0.0;
  double ms_p99 = 0.0;
  double ms_max = 0.0;
  std::optional<double> resume_s;  // the slowest first result after a disconnect ended
  double wall_s = 0.0;
  std::size_t queue_high_water = 0;
  // Over the samples: every counter never fell; the high-water mark and resident memory at
  // the end of the warm-up (the first tenth of the frames) and at the end.
  bool monotonic = true;
  std::size_t queue_high_water_warm = 0;
  double rss_mb_warm = 0.0;
  double rss_mb_end = 0.0;
  std::optional<HilGigeStats> gige;
  std::optional<GigeSceneTofStats> tof;  // camera.tof = "usb"
};

struct HilRun {
  std::vector<HilFrame> frames;
  std::vector<HilSample> samples;
  HilSummary summary;
  std::vector<std::string> failed;  // thresholds not met, as "name: value against limit"
  std::vector<std::string> names;   // the objects, in class order
  std::string thread_setup;         // what the workers' setup reported
};

// The scenario's objects (their light fields made or found in the cache), in class order.
expected<EvalObjects, std::string> load_scenario_objects(const Scenario& scenario,
                                                         const HilOptions& options);

// `progress(done, total, run_so_far)` is called about once a second of wall time.
using HilProgress = std::function<void(std::uint64_t, std::uint64_t, const HilSummary&)>;
// Errors: models or light fields that cannot be made, a pipeline that cannot be set up.
expected<HilRun, std::string> run_scenario(const Scenario& scenario, const HilOptions& options,
                                           const HilProgress& progress);

}  // namespace lfr::tools
