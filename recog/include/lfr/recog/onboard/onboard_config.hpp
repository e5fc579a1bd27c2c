#pragma once
// The onboard module's configuration, from a TOML file: what objects it knows (the database
// and the light fields it was trained from), the camera's intrinsics, the pipeline's timing
// and threads, and the recogniser's effort. The file is untrusted input: every key is known
// and type- and range-checked, and the first thing wrong comes back as one line naming the
// file, the line and the key ("onboard.toml:12: pipeline.workers: an integer in 1..8"). The
// text is ASCII (comments too). Paths are taken relative to the file's folder. Parsing is init
// work: it allocates.
//
//   [objects]
//   database = "objects.lfm"
//   light_fields = ["duck.lf", "spot.lf"]
//   in_blocks = false             # bc1_bc4, etc2_eac maps sampled in their blocks where the
//                                 # file holds them: 1 byte a texel in memory, not 5, for
//                                 # slower views (lf::PreparedMaps::blocks)
//   [camera]                      # the frames' size and pinhole intrinsics, pixels
//   width = 640
//   height = 480
//   fx = 525.0
//   fy = 525.0
//   cx = 319.5
//   cy = 239.5
//   [pipeline]                    # every key optional; the defaults are PipelineConfig's
//   frame_rate_hz = 30.0
//   latency_budget_ms = 100.0
//   margin_ms = 1.0
//   work_budget_ms = 35.0         # what a frame may spend from its start; 0: to the deadline
//   workers = 2
//   queue = 4
//   reduced_iterations = 8
//   adapt = true
//   cpus = [0, 1]
//   policy = "fifo"               # normal | fifo | round_robin
//   priority = 10
//   lock_memory = false
//   [pipeline.budgets]            # the stage estimates' start, milliseconds
//   front_ms = 4.0
//   match_ms = 12.0
//   refine_ms = 24.0
//   reduced_refine_ms = 10.0
//   [recogniser]                  # every key optional; the defaults are RecogniserConfig's
//   candidates = 3
//   prestage_gate = 0.0           # drop classes under this share of the best pre-stage match
//   views_per_class = 16
//   rolls = 12
//   sift_size = 256
//   keypoints = 400
//   levels = [32, 64]
//   refine_iterations = 30
//   starts = 3
//   start_iterations = 6
//   align_iterations = 8
//   flip_twins = true
//   render_mode = "fast"          # naive, paper, fast, warp (lf::RenderMode): the CPU
//                                 # renderers' mode for the candidate views

#include <string>
#include <string_view>
#include <vector>

#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"
#include "lfr/recog/pose/recogniser.hpp"

namespace lfr::recog {

struct OnboardConfig {
  std::string database;                   // resolved against the file's folder
  std::vector<std::string> light_fields;  // likewise
  bool in_blocks = false;                 // PreparedMaps::blocks where the codec allows it
  lf::Intrinsics camera;
  PipelineConfig pipeline;      // max_width and max_height are the camera's
  RecogniserConfig recogniser;  // likewise
};

// `source` names the text in errors; relative paths are resolved against `base_dir`.
expected<OnboardConfig, std::string> parse_onboard_config(std::string_view text,
                                                          std::string_view source,
                                                          std::string_view base_dir);
// Reads the file (at most 1 MiB) and parses it.
expected<OnboardConfig, std::string> load_onboard_config(const std::string& path);

}  // namespace lfr::recog
