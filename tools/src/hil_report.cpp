#include "hil_report.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "contact_sheet.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/lf/storage/light_field_file.hpp"

namespace lfr::tools {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kSheetFrames = 12;

// Degradation levels' colours (BGR): full green, fewer iterations yellow, no refinement
// orange, pre-stage only purple.
const std::array<cv::Scalar, recog::kDegradations> kLevelColours{
    cv::Scalar(60, 170, 60), cv::Scalar(0, 200, 230), cv::Scalar(0, 130, 255),
    cv::Scalar(180, 60, 160)};

std::string fixed(double v, int digits) {
  char s[32];
  std::snprintf(s, sizeof s, "%.*f", digits, v);
  return s;
}

void label(cv::Mat& m, const std::string& text, cv::Point at, double scale = 0.45,
           const cv::Scalar& colour = cv::Scalar(30, 30, 30)) {
  cv::putText(m, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// The frames the sheet shows: the worst few (wrong class, or the largest ADD), then frames
// evenly through the run, in time order.
std::vector<const HilFrame*> sheet_frames(const HilRun& run) {
  std::vector<const HilFrame*> seen;
  for (const HilFrame& f : run.frames) {
    if (f.result && f.truth_class >= 0) {
      seen.push_back(&f);
    }
  }
  std::vector<const HilFrame*> worst = seen;
  std::sort(worst.begin(), worst.end(), [](const HilFrame* a, const HilFrame* b) {
    return (a->class_ok ? a->add_d : 1e9) > (b->class_ok ? b->add_d : 1e9);
  });
  std::vector<const HilFrame*> out;
  for (const HilFrame* f : worst) {
    if (out.size() >= kSheetFrames / 3 || (f->class_ok && f->add_d < 0.1)) {
      break;
    }
    out.push_back(f);
  }
  const std::size_t even = kSheetFrames - out.size();
  for (std::size_t i = 0; i < even && !seen.empty(); ++i) {
    const HilFrame* f = seen[i * seen.size() / even];
    if (std::find(out.begin(), out.end(), f) == out.end()) {
      out.push_back(f);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const HilFrame* a, const HilFrame* b) { return a->sequence < b->sequence; });
  return out;
}

expected<void, std::string> write_frames(const std::string& path, const Scenario& sc,
                                         const HilOptions& options, const HilRun& run) {
  auto objects = load_scenario_objects(sc, options);
  if (!objects) {
    return unexpected(objects.error());
  }
  std::vector<lf::LightFieldFile> files;
  std::vector<lf::CpuRenderer> renderers;
  std::vector<lf::MeshRasteriser> rasterisers;
  files.reserve(objects->light_fields.size());
  for (std::size_t c = 0; c < objects->light_fields.size(); ++c) {
    auto file = lf::LightFieldFile::open(objects->light_fields[c]);
    if (!file) {
      return unexpected(objects->light_fields[c] + ": " + std::string(lf::message(file.error())));
    }
    files.push_back(std::move(*file));
    auto renderer = lf::CpuRenderer::create(files.back());
    auto rasteriser =
        lf::MeshRasteriser::create(objects->objects[c].mesh, sc.camera.width, sc.camera.height);
    if (!renderer || !rasteriser) {
      return unexpected("cannot render " + objects->names[c] + " for the report");
    }
    renderers.push_back(std::move(*renderer));
    rasterisers.push_back(std::move(*rasteriser));
  }
  const std::vector<const HilFrame*> chosen = sheet_frames(run);
  std::vector<lf::ViewImage> inputs;
  std::vector<lf::ViewImage> views;
  inputs.reserve(chosen.size());
  views.reserve(chosen.size());
  std::vector<ContactTile> tiles;
  for (const HilFrame* f : chosen) {
    const recog::Recognition& r = f->result->recognition;
    const auto truth = static_cast<std::size_t>(f->truth_class);
    inputs.emplace_back(sc.camera.pixels());
    views.emplace_back(sc.camera.pixels());
    // The input again (the rig's frames are deterministic: the mesh at the truth).
    if (!rasterisers[truth].render(sc.camera, f->truth, inputs.back().buffers())) {
      return unexpected("cannot render frame " + std::to_string(f->sequence));
    }
    const bool posed = r.status == recog::RecognitionStatus::converged ||
                       r.status == recog::RecognitionStatus::deadline;
    std::string answer = "nothing";
    if (r.status != recog::RecognitionStatus::no_match) {
      answer = run.names[r.class_id];
    }
    if (posed) {
      const SceneObject& o = objects->objects[r.class_id];
      const auto drawn = draw_pose_overlay(inputs.back().rgb, sc.camera, r.pose, o.sphere.radius,
                                           {255, 255, 0}, o.sphere.centre);
      if (!drawn) {
        return unexpected(drawn.error());
      }
      if (!renderers[r.class_id].render(sc.camera, r.pose, lf::RenderMode::fast,
                                        views.back().buffers())) {
        return unexpected("cannot synthesise the view of frame " + std::to_string(f->sequence));
      }
    }
    std::string candidates;
    for (std::size_t i = 0; i < r.candidate_count && i < 3; ++i) {
      candidates += (i == 0 ? "" : " ") + run.names[r.candidates[i].class_id].substr(0, 5) + " " +
                    fixed(r.candidates[i].prestage, 1);
    }
    // Short captions: each sits under its own 320-pixel tile.
    tiles.push_back({sc.camera.width, sc.camera.height, inputs.back().rgb,
                     "#" + std::to_string(f->sequence) + " " + fixed(f->t_s, 1) + "s " +
                         run.names[truth] + " -> " + answer + " " + fixed(f->ms, 0) + " ms"});
    tiles.push_back({sc.camera.width, sc.camera.height, views.back().rgb,
                     std::string(recog::name(f->result->degradation)).substr(0, 8) + " ADD " +
                         (std::isfinite(f->add_d) ? fixed(f->add_d, 2) : "-") + " | " +
                         candidates});
  }
  if (tiles.empty()) {
    return unexpected("no frame with an object was processed: no frames to show");
  }
  return write_contact_sheet(path, tiles, 4, 320);
}

// One histogram panel per stage and for the whole latency.
expected<void, std::string> write_latency(const std::string& path, const HilRun& run) {
  constexpr int kW = 360;
  constexpr int kH = 220;
  const std::array<const char*, 6> names{"find",       "prestage", "sift",
                                         "initialise", "refine",   "capture to result"};
  std::array<std::vector<double>, 6> values;
  for (const HilFrame& f : run.frames) {
    if (!f.result) {
      continue;
    }
    const recog::RecognitionTimes& ms = f.result->recognition.ms;
    const std::array<double, 6> v{ms.find, ms.prestage, ms.sift, ms.initialise, ms.refine, f.ms};
    for (std::size_t i = 0; i < v.size(); ++i) {
      values[i].push_back(v[i]);
    }
  }
  cv::Mat sheet(2 * kH, 3 * kW, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t p = 0; p < names.size(); ++p) {
    cv::Mat panel =
        sheet(cv::Rect(static_cast<int>(p % 3) * kW, static_cast<int>(p / 3) * kH, kW, kH));
    const std::vector<double>& v = values[p];
    const double top = v.empty() ? 1.0 : std::max(1.0, *std::max_element(v.begin(), v.end()));
    constexpr int kBins = 40;
    std::array<int, kBins> bins{};
    for (const double x : v) {
      bins[static_cast<std::size_t>(std::min(kBins - 1, static_cast<int>(x / top * kBins)))]++;
    }
    const int most = std::max(1, *std::max_element(bins.begin(), bins.end()));
    const cv::Rect plot(30, 30, kW - 50, kH - 70);
    cv::rectangle(panel, plot, cv::Scalar(200, 200, 200));
    for (int b = 0; b < kBins; ++b) {
      const int h = bins[static_cast<std::size_t>(b)] * plot.height / most;
      const int x0 = plot.x + b * plot.width / kBins;
      const int x1 = plot.x + (b + 1) * plot.width / kBins - 1;
      cv::rectangle(panel, cv::Point(x0, plot.y + plot.height - h),
                    cv::Point(x1, plot.y + plot.height), cv::Scalar(180, 120, 40), cv::FILLED);
    }
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    const auto at = [&](double q) {
      return sorted.empty() ? 0.0 : sorted[static_cast<std::size_t>(q * double(sorted.size() - 1))];
    };
    label(panel, names[p], cv::Point(30, 20), 0.5);
    label(panel, "0", cv::Point(26, plot.y + plot.height + 16), 0.4);
    label(panel, fixed(top, 1) + " ms",
          cv::Point(plot.x + plot.width - 60, plot.y + plot.height + 16), 0.4);
    label(panel, "p50 " + fixed(at(0.5), 1) + "  p99 " + fixed(at(0.99), 1) + " ms",
          cv::Point(30, kH - 10), 0.45);
  }
  if (!cv::imwrite(path, sheet)) {
    return unexpected("cannot write " + path);
  }
  return {};
}

// Latency per frame over the run, by level; drops, late frames and the camera's absences.
expected<void, std::string> write_timeline(const std::string& path, const Scenario& sc,
                                           const HilRun& run) {
  constexpr int kW = 1200;
  constexpr int kH = 420;
  cv::Mat m(kH, kW, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect plot(60, 30, kW - 90, kH - 110);
  const double end = run.frames.empty() ? 1.0 : std::max(1e-3, run.frames.back().t_s);
  const double budget =
      std::chrono::duration<double, std::milli>(sc.pipeline.latency_budget).count();
  double top = budget > 0.0 ? budget * 1.2 : 100.0;
  for (const HilFrame& f : run.frames) {
    top = std::max(top, f.ms * 1.1);
  }
  const auto x_of = [&](double t) { return plot.x + static_cast<int>(t / end * plot.width); };
  const auto y_of = [&](double ms) {
    return plot.y + plot.height - static_cast<int>(std::min(ms, top) / top * plot.height);
  };
  for (const TimeInterval& d : sc.faults.disconnects) {
    cv::rectangle(m, cv::Point(x_of(d.from_s), plot.y),
                  cv::Point(x_of(std::min(d.to_s, end)), plot.y + plot.height),
                  cv::Scalar(225, 225, 225), cv::FILLED);
  }
  cv::rectangle(m, plot, cv::Scalar(160, 160, 160));
  if (budget > 0.0) {
    cv::line(m, cv::Point(plot.x, y_of(budget)), cv::Point(plot.x + plot.width, y_of(budget)),
             cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
    label(m, "deadline " + fixed(budget, 0) + " ms", cv::Point(plot.x + 4, y_of(budget) - 4), 0.4,
          cv::Scalar(0, 0, 200));
  }
  for (const HilFrame& f : run.frames) {
    const int x = x_of(f.t_s);
    if (f.result) {
      const cv::Scalar& c = kLevelColours[static_cast<std::size_t>(f.result->degradation)];
      cv::circle(m, cv::Point(x, y_of(f.ms)), 2, c, cv::FILLED, cv::LINE_AA);
      if (f.result->late) {
        cv::circle(m, cv::Point(x, y_of(f.ms)), 5, cv::Scalar(0, 0, 220), 1, cv::LINE_AA);
      }
    } else if (f.fate == "not_sent") {
      cv::line(m, cv::Point(x, plot.y + plot.height + 4), cv::Point(x, plot.y + plot.height + 10),
               cv::Scalar(150, 150, 150));
    } else {
      cv::drawMarker(m, cv::Point(x, plot.y + plot.height + 18), cv::Scalar(0, 0, 220),
                     cv::MARKER_TILTED_CROSS, 7);
    }
  }
  label(m, "latency, capture to result (ms) over the run (s): " + sc.name, cv::Point(60, 20), 0.5);
  label(m, "0", cv::Point(40, plot.y + plot.height), 0.4);
  label(m, fixed(top, 0), cv::Point(20, plot.y + 10), 0.4);
  label(m, fixed(end, 1) + " s", cv::Point(plot.x + plot.width - 40, plot.y + plot.height + 36),
        0.4);
  int lx = 60;
  for (const recog::Degradation l : recog::kAllDegradations) {
    cv::circle(m, cv::Point(lx, kH - 22), 4, kLevelColours[static_cast<std::size_t>(l)],
               cv::FILLED);
    label(m, std::string(recog::name(l)), cv::Point(lx + 8, kH - 18), 0.42);
    lx += 170;
  }
  cv::drawMarker(m, cv::Point(lx, kH - 22), cv::Scalar(0, 0, 220), cv::MARKER_TILTED_CROSS, 7);
  label(m, "dropped", cv::Point(lx + 8, kH - 18), 0.42);
  cv::line(m, cv::Point(lx + 100, kH - 26), cv::Point(lx + 100, kH - 18),
           cv::Scalar(150, 150, 150));
  label(m, "not sent (grey band: camera gone)", cv::Point(lx + 108, kH - 18), 0.42);
  if (!cv::imwrite(path, m)) {
    return unexpected("cannot write " + path);
  }
  return {};
}

constexpr const char* kReadme = R"(# HIL run report

- `frames.png`: frames through the run, in pairs. Left: the camera frame, with the estimated
  pose drawn over it: the object's x, y and z axes (red, green, blue) and the outline of its
  bounding sphere (yellow). Right: the view the object's light field synthesises at that pose:
  when the estimate is right, it is the left frame's object, in the same place and turn. The
  caption under each pair says the frame, its time, the truth -> the answer, the degradation
  level it ran at, its latency and its ADD error as a share of the object's diameter (a pose
  is counted right under 0.1); under the synthesised view, the pre-stage's candidate classes
  with their similarity. The first frames shown are the worst of the run, if any went wrong.
- `latency.png`: how long each stage took (find the object, pre-stage, SIFT and PnP, initial
  poses, refinement) and the whole capture-to-result latency, as histograms with p50 and p99.
- `timeline.png`: every frame's latency over the run, coloured by the level the pipeline ran
  it at (green: full; yellow: fewer refinement iterations; orange: no refinement; purple:
  pre-stage only), a red ring where it finished after its deadline (the red line), a red cross
  where it was dropped, a grey tick where no frame came (the camera gone, shaded, or a missed
  trigger).
- `summary.json`: the run's numbers (lfr hil --json); `frames.jsonl`: one line per frame;
  `samples.jsonl`: the counters, the queue's high-water mark and the resident memory about a
  hundred times over the run (what a soak shows: nothing goes backwards, nothing grows).
)";

}  // namespace

expected<void, std::string> write_hil_report(const std::string& dir, const Scenario& scenario,
                                             const HilOptions& options, const HilRun& run,
                                             const nlohmann::ordered_json& summary) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return unexpected("cannot make " + dir + ": " + ec.message());
  }
  if (auto w = write_frames(dir + "/frames.png", scenario, options, run); !w) {
    return w;
  }
  if (auto w = write_latency(dir + "/latency.png", run); !w) {
    return w;
  }
  if (auto w = write_timeline(dir + "/timeline.png", scenario, run); !w) {
    return w;
  }
  std::ofstream(dir + "/summary.json") << summary.dump(2) << '\n';
  std::ofstream lines(dir + "/frames.jsonl");
  for (const HilFrame& f : run.frames) {
    nlohmann::ordered_json j = {
        {"sequence", f.sequence},
        {"t_s", f.t_s},
        {"fate", f.fate},
        {"truth", f.truth_class >= 0 ? run.names[static_cast<std::size_t>(f.truth_class)] : ""}};
    if (f.result) {
      const recog::Recognition& r = f.result->recognition;
      j["level"] = recog::name(f.result->degradation);
      j["status"] = recog::name(r.status);
      j["class"] = r.status == recog::RecognitionStatus::no_match ? "" : run.names[r.class_id];
      j["class_ok"] = f.class_ok;
      j["add_d"] =
          std::isfinite(f.add_d) ? nlohmann::ordered_json(f.add_d) : nlohmann::ordered_json();
      j["ms"] = f.ms;
      j["late"] = f.result->late;
      j["stages_ms"] = {r.ms.find, r.ms.prestage, r.ms.sift, r.ms.initialise, r.ms.refine};
    }
    lines << j.dump() << '\n';
  }
  std::ofstream samples(dir + "/samples.jsonl");
  for (const HilSample& m : run.samples) {
    samples << nlohmann::ordered_json{{"frame", m.frame},
                                      {"received", m.received},
                                      {"processed", m.processed},
                                      {"dropped", m.dropped},
                                      {"deadline_misses", m.deadline_misses},
                                      {"degraded", m.degraded},
                                      {"queue_high_water", m.queue_high_water},
                                      {"rss_mb", m.rss_mb}}
                   .dump()
            << '\n';
  }
  std::ofstream(dir + "/README.md") << kReadme;
  if (!lines.flush() || !samples.flush()) {
    return unexpected("cannot write " + dir + "/frames.jsonl or samples.jsonl");
  }
  return {};
}

}  // namespace lfr::tools
