#pragma once
// The report of a HIL run (lfr hil --report DIR, ./lfr.sh demo), for a person to look at:
//
//   DIR/frames.png     frames through the run: each input with the estimated pose drawn on it
//                      (the object's axes, its bounding sphere's outline), beside the view the
//                      light field synthesises at that pose; captions say the truth, the
//                      answer, the level it ran at, its time and the pre-stage's candidates
//   DIR/latency.png    the distribution of each stage's time and of capture-to-result latency
//   DIR/timeline.png   latency frame by frame over the run, coloured by degradation level,
//                      with dropped and late frames and the camera's absences marked
//   DIR/summary.json   the run's summary (as lfr hil --json prints it)
//   DIR/frames.jsonl   one line per frame: its fate, level, status, class, ADD, stage times
//   DIR/README.md      how to read the above

#include <string>

#include <nlohmann/json.hpp>

#include "hil_run.hpp"
#include "hil_scenario.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::tools {

// `light_fields` in class order (HilRun::light_fields). Errors: a folder or picture that
// cannot be written, a light field that cannot be opened.
expected<void, std::string> write_hil_report(const std::string& dir, const Scenario& scenario,
                                             const HilOptions& options, const HilRun& run,
                                             const nlohmann::ordered_json& summary);

}  // namespace lfr::tools
