// lfr eval pose: the recogniser on synthetic camera frames rendered from meshes with the
// ground-truth rasteriser (never from the light fields it recognises with): class accuracy,
// ADD-0.1d, rotation and translation errors, time per frame; for the full recogniser and
// its variants (PnP alone, PnP + refinement, the views alone + refinement, no refinement).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli_options.hpp"
#include "command.hpp"
#include "contact_sheet.hpp"
#include "eval_objects.hpp"
#include "lfr/platform/steady_clock.hpp"
#include "mesh_loader.hpp"
#include "model_cache.hpp"
#include "pose_error.hpp"
#include "pose_scene.hpp"
#include "progress_bar.hpp"
#include "recogniser_setup.hpp"

namespace lfr::tools {
namespace {

namespace fs = std::filesystem;

struct EvalPoseArgs {
  std::vector<std::string> models;
  std::size_t n = 20;
  std::uint64_t seed = 1;
  bool depth = false;
  bool clutter = false;
  float occlusion = 0.0f;
  bool lighting = false;
  bool noise = false;
  double deadline_ms = 1000.0;
  Backend backend = Backend::cpu;
  std::uint32_t cameras = 642;
  std::uint32_t resolution = 256;
  std::uint32_t views = 162;
  std::uint32_t view_size = 160;
  std::string cache;
  std::vector<std::string> backgrounds;
  std::vector<std::string> symmetric;
  bool no_variants = false;
  std::string pictures;
  bool per_frame = false;
  bool json = false;
  // The recogniser's knobs, for measuring what each costs and buys.
  std::vector<std::uint32_t> levels{32, 64};
  std::uint32_t starts = 3;
  std::uint32_t init_candidates = 16;
  std::uint32_t refine_iterations = 30;
  std::uint32_t align_iterations = 8;
  std::uint32_t aligned_rendered = 8;
  bool no_colour_mask = false;
  bool no_contour = false;
  bool no_twins = false;
};

struct Variant {
  const char* name;
  bool pnp_init;
  bool view_init;
  bool refine;
};
// The full recogniser first; the others are what the issue asks to compare it with.
constexpr Variant kVariants[] = {{"full", true, true, true},
                                 {"pnp_only", true, false, false},
                                 {"pnp_refine", true, false, true},
                                 {"views_refine", false, true, true},
                                 {"no_refine", true, true, false}};

// The photographs behind cluttered scenes: the given files, or every image in the given
// folders.
std::vector<std::string> photographs(const std::vector<std::string>& specs) {
  std::vector<std::string> out;
  for (const std::string& s : specs) {
    if (fs::is_directory(s)) {
      for (const fs::path& e : sorted_entries(s)) {
        const std::string ext = e.extension().string();
        const bool depth_image = e.stem().string().find("depth") != std::string::npos;
        if ((ext == ".png" || ext == ".jpg") && !depth_image) {
          out.push_back(e.string());
        }
      }
    } else {
      out.push_back(s);
    }
  }
  return out;
}

struct SceneOutcome {
  double add_ratio = INFINITY;  // ADD (or ADD-S) over the diameter
  std::size_t scene = 0;
  std::vector<std::uint8_t> picture;
  std::string caption;
};

struct Evaluation {
  std::vector<PoseErrorSummary> summaries{std::size(kVariants)};
  std::map<std::string, std::size_t> statuses;  // of the full recogniser
  std::size_t no_worse_than_init = 0;
  std::vector<SceneOutcome> outcomes;
  std::vector<recog::RecognitionTimes> stage_ms;  // of the full recogniser, per frame
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
};

// Tiles of the contact sheets: the square around the object's box, twice its size, at this
// many pixels a side (a person looks at the object, not at the empty frame around it).
constexpr std::uint32_t kTile = 240;

std::vector<std::uint8_t> around_object(const std::vector<std::uint8_t>& rgb,
                                        const lf::Intrinsics& k, const std::array<int, 4>& roi) {
  const int side = std::max({roi[2], roi[3], 8}) * 2;
  const int x0 = roi[0] + roi[2] / 2 - side / 2;
  const int y0 = roi[1] + roi[3] / 2 - side / 2;
  std::vector<std::uint8_t> out(std::size_t{kTile} * kTile * 3, 0);
  for (std::uint32_t y = 0; y < kTile; ++y) {
    for (std::uint32_t x = 0; x < kTile; ++x) {
      const int sx = x0 + static_cast<int>(x) * side / static_cast<int>(kTile);
      const int sy = y0 + static_cast<int>(y) * side / static_cast<int>(kTile);
      if (sx < 0 || sy < 0 || sx >= static_cast<int>(k.width) || sy >= static_cast<int>(k.height)) {
        continue;
      }
      const std::size_t from =
          (static_cast<std::size_t>(sy) * k.width + static_cast<std::size_t>(sx)) * 3;
      const std::size_t to = (std::size_t{y} * kTile + x) * 3;
      std::copy_n(rgb.begin() + static_cast<std::ptrdiff_t>(from), 3,
                  out.begin() + static_cast<std::ptrdiff_t>(to));
    }
  }
  return out;
}

}  // namespace

namespace {

// best.png and worst.png: the six frames with the smallest and the largest errors.
expected<void, std::string> write_pictures(const std::string& folder,
                                           std::vector<SceneOutcome>& outcomes) {
  std::sort(outcomes.begin(), outcomes.end(),
            [](const SceneOutcome& x, const SceneOutcome& y) { return x.add_ratio < y.add_ratio; });
  const std::size_t k = std::min<std::size_t>(6, outcomes.size() / 2 + 1);
  std::vector<ContactTile> best;
  std::vector<ContactTile> worst;
  for (std::size_t i = 0; i < k && i < outcomes.size(); ++i) {
    const auto& b = outcomes[i];
    const auto& w = outcomes[outcomes.size() - 1 - i];
    best.push_back({kTile, kTile, b.picture, b.caption});
    worst.push_back({kTile, kTile, w.picture, w.caption});
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  for (const auto& [file, tiles] : {std::pair{"best.png", &best}, std::pair{"worst.png", &worst}}) {
    const std::string path = (fs::path(folder) / file).string();
    if (auto written = write_contact_sheet(path, *tiles, 3, static_cast<int>(kTile)); !written) {
      return written;
    }
  }
  return {};
}

SceneOptions scene_options_of(const EvalPoseArgs& a) {
  SceneOptions o;
  o.clutter = a.clutter;
  o.occlusion = a.occlusion;
  o.lighting = a.lighting;
  o.noise = a.noise;
  o.depth = a.depth;
  o.seed = a.seed;
  return o;
}

recog::RecogniserConfig recogniser_config(const EvalPoseArgs& a, const SceneOptions& scenes) {
  recog::RecogniserConfig config;
  config.max_width = scenes.width;
  config.max_height = scenes.height;
  config.levels = {};
  std::copy(a.levels.begin(), a.levels.end(), config.levels.begin());
  config.starts = a.starts;
  config.views_per_class = a.init_candidates;
  config.refine_iterations = a.refine_iterations;
  config.align_iterations = a.align_iterations;
  config.aligned_per_class = a.aligned_rendered;
  config.colour_mask = !a.no_colour_mask;
  config.contour_align = !a.no_contour;
  config.flip_twins = !a.no_twins;
  return config;
}

// The full recogniser's figures of one frame beyond the summary: its status, whether it
// ended no worse than it started, the per-frame record and the picture.
void record_frame(const EvalPoseArgs& a, const PoseScene& scene,
                  const recog::RecogniserFrame& frame, const recog::Recognition& r, double err,
                  double diameter, const EvalObjects& objects, LoadedRecogniser& loaded,
                  std::size_t i, Evaluation& eval) {
  const bool answered = r.status == recog::RecognitionStatus::converged ||
                        r.status == recog::RecognitionStatus::deadline;
  const bool class_ok = answered && r.class_id == scene.class_id;
  ++eval.statuses[std::string(recog::name(r.status))];
  const double init_err =
      answered ? pose_error(r.initial_pose, scene.truth, objects.points[scene.class_id],
                            objects.symmetric[scene.class_id])
               : INFINITY;
  eval.no_worse_than_init += answered && err <= init_err * 1.001 + 1e-9 ? 1 : 0;
  if (a.per_frame) {
    eval.frames.push_back(
        {{"object", objects.names[scene.class_id]},
         {"class", answered ? objects.names[r.class_id] : std::string()},
         {"status", std::string(recog::name(r.status))},
         {"init", std::string(recog::name(r.init))},
         {"add_d", err / diameter},
         {"init_add_d", init_err / diameter},
         {"rot_err_deg", answered ? rotation_error_deg(r.pose, scene.truth) : 180.0},
         {"init_rot_err_deg", answered ? rotation_error_deg(r.initial_pose, scene.truth) : 180.0},
         {"trans_err_mm", answered ? 1000.0 * translation_error_m(r.pose, scene.truth) : 1000.0},
         {"translation_m", {r.pose.translation.x, r.pose.translation.y, r.pose.translation.z}},
         {"true_translation_m",
          {scene.truth.translation.x, scene.truth.translation.y, scene.truth.translation.z}},
         {"pnp_inliers", r.pnp_inliers},
         {"iterations", r.iterations},
         {"score", r.score},
         {"truth_score", loaded.recogniser->score(frame, scene.class_id, scene.truth)},
         {"ms", r.ms.total},
         {"stages", stages_json(r.ms)}});
  }
  eval.stage_ms.push_back(r.ms);
  SceneOutcome out;
  out.scene = i;
  out.add_ratio = class_ok ? err / diameter : INFINITY;
  if (!a.pictures.empty()) {
    std::vector<std::uint8_t> frame_picture = scene.rgb;
    if (answered) {
      draw_recognition(frame_picture, scene.k, r, loaded);
    }
    out.picture = around_object(frame_picture, scene.k, scene.roi);
    char caption[160];
    std::snprintf(caption, sizeof caption, "#%zu %s>%s %.2fd %.0fdeg", i,
                  objects.names[scene.class_id].c_str(),
                  answered ? objects.names[r.class_id].c_str() : "-", err / diameter,
                  answered ? rotation_error_deg(r.pose, scene.truth) : 180.0);
    out.caption = caption;
  }
  eval.outcomes.push_back(std::move(out));
}

// Each stage's median over the frames, stage by stage (not one frame's).
recog::RecognitionTimes stage_medians(const std::vector<recog::RecognitionTimes>& all) {
  const auto median = [&](double recog::RecognitionTimes::*field) {
    std::vector<double> v;
    v.reserve(all.size());
    for (const recog::RecognitionTimes& t : all) {
      v.push_back(t.*field);
    }
    if (v.empty()) {
      return 0.0;
    }
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  recog::RecognitionTimes m;
  m.find = median(&recog::RecognitionTimes::find);
  m.prestage = median(&recog::RecognitionTimes::prestage);
  m.sift = median(&recog::RecognitionTimes::sift);
  m.initialise = median(&recog::RecognitionTimes::initialise);
  m.refine = median(&recog::RecognitionTimes::refine);
  m.total = median(&recog::RecognitionTimes::total);
  return m;
}

int run_eval_pose(const EvalPoseArgs& a) {
  const std::string cache = a.cache.empty() ? default_cache() : a.cache;
  auto loaded_objects = load_eval_objects(a.models, a.cameras, a.resolution, a.symmetric, cache);
  if (!loaded_objects) {
    std::cerr << "lfr eval pose: " << loaded_objects.error() << '\n';
    return 1;
  }
  const std::vector<std::string>& lfs = loaded_objects->light_fields;
  const auto& points = loaded_objects->points;
  const auto& symmetric = loaded_objects->symmetric;
  auto db_path = cached_database(lfs, a.views, a.view_size, cache);
  if (!db_path) {
    std::cerr << "lfr eval pose: " << db_path.error() << '\n';
    return 1;
  }
  const SceneOptions scene_options = scene_options_of(a);
  auto generator = PoseSceneGenerator::create(std::move(loaded_objects->objects),
                                              photographs(a.backgrounds), scene_options);
  if (!generator) {
    std::cerr << "lfr eval pose: " << generator.error() << '\n';
    return 1;
  }
  const recog::RecogniserConfig config = recogniser_config(a, scene_options);
  SteadyClock clock;
  auto loaded = load_recogniser(*db_path, lfs, a.backend, config, clock, "lfr eval pose");
  if (!loaded) {
    std::cerr << loaded.error() << '\n';
    return 1;
  }
  // The database's class ids are the light fields' order, which is the generator's.
  const auto budget = std::chrono::duration_cast<Duration>(
      std::chrono::duration<double, std::milli>(a.deadline_ms));
  const std::size_t variants = a.no_variants ? 1 : std::size(kVariants);
  Evaluation eval;
  ProgressBar bar("eval pose", "frames");
  for (std::size_t i = 0; i < a.n; ++i) {
    auto scene = generator->next();
    if (!scene) {
      std::cerr << "lfr eval pose: " << scene.error() << '\n';
      return 1;
    }
    recog::RecogniserFrame frame;
    frame.k = scene->k;
    frame.rgb = scene->rgb;
    frame.depth = scene->depth;
    frame.roi = recog::Roi{scene->roi[0], scene->roi[1], scene->roi[2], scene->roi[3]};
    const auto& o = generator->objects()[scene->class_id];
    const double diameter = 2.0 * o.sphere.radius;
    for (std::size_t v = 0; v < variants; ++v) {
      if (!loaded->recogniser->set_stages(kVariants[v].pnp_init, kVariants[v].view_init,
                                          kVariants[v].refine)) {
        std::cerr << "lfr eval pose: variant " << kVariants[v].name << " refused\n";
        return 1;
      }
      const recog::Recognition r =
          loaded->recogniser->recognise(frame, Deadline::after(clock, budget));
      const bool answered = r.status == recog::RecognitionStatus::converged ||
                            r.status == recog::RecognitionStatus::deadline;
      const bool class_ok = answered && r.class_id == scene->class_id;
      const double err = answered ? pose_error(r.pose, scene->truth, points[scene->class_id],
                                               symmetric[scene->class_id])
                                  : INFINITY;
      eval.summaries[v].add(class_ok, err, diameter,
                            answered ? rotation_error_deg(r.pose, scene->truth) : 180.0,
                            answered ? translation_error_m(r.pose, scene->truth) : 1.0, r.ms.total);
      if (v != 0) {
        continue;
      }
      record_frame(a, *scene, frame, r, err, diameter, *loaded_objects, *loaded, i, eval);
    }
    bar.update(i + 1, a.n);
  }
  bar.finish();
  nlohmann::ordered_json j = eval.summaries[0].to_json();
  nlohmann::ordered_json by_variant = nlohmann::ordered_json::object();
  for (std::size_t v = 1; v < variants; ++v) {
    by_variant[kVariants[v].name] = eval.summaries[v].to_json();
  }
  j["variants"] = by_variant;
  j["stage_ms_p50"] = stages_json(stage_medians(eval.stage_ms));
  j["statuses"] = eval.statuses;
  j["no_worse_than_init"] =
      a.n == 0 ? 0.0 : static_cast<double>(eval.no_worse_than_init) / static_cast<double>(a.n);
  j["objects"] = loaded_objects->names;
  j["backend"] = loaded->backend_name();
  j["deadline_ms"] = a.deadline_ms;
  j["recogniser"] = {{"levels", a.levels},
                     {"starts", a.starts},
                     {"init_candidates", a.init_candidates},
                     {"refine_iterations", a.refine_iterations},
                     {"align_iterations", a.align_iterations},
                     {"aligned_rendered", a.aligned_rendered},
                     {"colour_mask", !a.no_colour_mask},
                     {"contour_align", !a.no_contour},
                     {"flip_twins", !a.no_twins}};
  j["options"] = {{"depth", a.depth},       {"clutter", a.clutter}, {"occlusion", a.occlusion},
                  {"lighting", a.lighting}, {"noise", a.noise},     {"seed", a.seed},
                  {"cameras", a.cameras},   {"res", a.resolution},  {"views", a.views}};
  if (a.per_frame) {
    j["frames"] = eval.frames;
  }
  if (!a.pictures.empty()) {
    if (auto written = write_pictures(a.pictures, eval.outcomes); !written) {
      std::cerr << "lfr eval pose: " << written.error() << '\n';
      return 1;
    }
    j["pictures"] = a.pictures;
  }
  if (a.json) {
    std::cout << j.dump() << '\n';
  } else {
    std::cout << j.dump(2) << '\n';
  }
  return 0;
}

}  // namespace

Command add_eval_pose_command(CLI::App& eval) {
  auto args = std::make_shared<EvalPoseArgs>();
  CLI::App* app = eval.add_subcommand(
      "pose", "Class and 6-DoF pose on frames rendered from meshes (ADD-0.1d, errors, time)");
  app->add_option("--models", args->models, "Meshes, or folders of them (one per sub-folder)")
      ->required();
  app->add_option("--n", args->n, "Frames")->check(CLI::Range(1, 100000))->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the frames")->capture_default_str();
  app->add_flag("--depth", args->depth, "Frames with (noisy, with --noise) depth");
  app->add_flag("--clutter", args->clutter, "Real photographs behind the object");
  app->add_option("--occlusion", args->occlusion, "Share of the object covered by occluders")
      ->check(CLI::Range(0.0f, 0.9f))
      ->capture_default_str();
  app->add_flag("--lighting", args->lighting, "Gain, gamma and colour cast changed per frame");
  app->add_flag("--noise", args->noise, "Sensor noise (and ToF-like depth noise)");
  app->add_option("--deadline-ms", args->deadline_ms, "Each frame's time budget")
      ->check(CLI::Range(0.0, 600000.0))
      ->capture_default_str();
  add_backend_option(*app, args->backend);
  app->add_option("--cameras", args->cameras, "Light-field cameras (12, 42, 162, 642, 2562)")
      ->capture_default_str();
  app->add_option("--res", args->resolution, "Light-field map resolution")
      ->check(CLI::Range(32u, 512u))
      ->capture_default_str();
  app->add_option("--views", args->views, "Database viewpoints per object")
      ->check(CLI::Range(1u, 65535u))
      ->capture_default_str();
  app->add_option("--view-size", args->view_size, "Database view side, pixels")
      ->check(CLI::Range(32u, 2048u))
      ->capture_default_str();
  app->add_option("--cache", args->cache,
                  "Where light fields and databases are kept "
                  "(default: $XDG_CACHE_HOME/lfr or ~/.cache/lfr)");
  app->add_option("--backgrounds", args->backgrounds,
                  "Photographs, or folders of them, behind cluttered frames");
  app->add_option("--symmetric", args->symmetric, "Objects scored by ADD-S (symmetric ones)");
  app->add_flag("--no-variants", args->no_variants, "Only the full recogniser");
  app->add_option("--pictures", args->pictures, "Folder for best.png and worst.png");
  app->add_flag("--per-frame", args->per_frame, "Also list every frame's figures (\"frames\")");
  app->add_option("--levels", args->levels,
                  "Refinement's comparison sizes, coarse to fine (pixels across the crop)")
      ->delimiter(',')
      ->expected(1, static_cast<int>(recog::kMaxRecogniserLevels))
      ->check(CLI::Range(8u, 512u))
      ->capture_default_str();
  app->add_option("--starts", args->starts, "Initial poses refined briefly before the best goes on")
      ->check(CLI::Range(1u, 8u))
      ->capture_default_str();
  app->add_option("--init-candidates", args->init_candidates,
                  "(view, roll) pairs per class rendered as initial poses")
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app->add_option("--refine-iterations", args->refine_iterations, "Refinement steps per level")
      ->check(CLI::Range(1u, 1000u))
      ->capture_default_str();
  app->add_option(
         "--align-iterations", args->align_iterations,
         "With depth: ICP steps aligning each initial pose to the frame's points (0: none)")
      ->check(CLI::Range(0u, 200u))
      ->capture_default_str();
  app->add_option("--aligned-rendered", args->aligned_rendered,
                  "With depth: aligned pairs per class rendered, those fitting best")
      ->check(CLI::Range(1u, 64u))
      ->capture_default_str();
  app->add_flag("--no-colour-mask", args->no_colour_mask,
                "Without depth: no silhouette from the colours the ROI's surroundings lack");
  app->add_flag("--no-contour", args->no_contour,
                "Without depth: initial poses not aligned to the silhouette's outline");
  app->add_flag("--no-twins", args->no_twins,
                "No half-turned twins: neither the best start's (about the silhouette's axes "
                "and the line of sight) nor, with depth, the best initial pose's other side");
  app->add_flag("--json", args->json, "Print one JSON object on one line");
  return {app, [args] { return run_eval_pose(*args); }};
}

}  // namespace lfr::tools
