// lfr bench render: light-field rendering speed over random views, medians and tails over
// many runs.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "lfr/recog/pose/pose_refiner.hpp"

#include "cli_options.hpp"
#include "cli_values.hpp"
#include "command.hpp"
#include "render_backend.hpp"

namespace lfr::tools {
namespace {

struct BenchRenderArgs {
  std::string lf;
  ImageSize size{128, 128};
  lf::RenderMode mode = lf::RenderMode::fast;
  Backend backend = Backend::cpu;
  unsigned threads = 1;
  unsigned views = 300;
  float distance = 2.0f;
  std::uint64_t seed = 1;
  unsigned batch = 0;         // 0: single views; K: batches of K candidates compared with a view
  unsigned around = 1;        // views in groups of this many around one random view
  bool decoded_maps = false;  // bc1_bc4 decoded at start, not sampled in its blocks
  bool colour_in_shader = false;  // GLES: etc2_eac's ETC2 blocks decoded in the shader
  bool json = false;
};

// `pose` with the object turned about its centre by up to kAroundDegrees (`turn`: an axis-angle
// direction scaled by up to 1 per component) and moved by up to kAroundShift of its radius
// (`shift`, the same): a candidate near a pose, as refinement renders them.
constexpr float kAroundDegrees = 3.0f;
constexpr float kAroundShift = 0.05f;
lf::Pose moved_about_centre(const lf::Pose& pose, const lf::LightFieldInfo& info,
                            const glm::vec3& turn, const glm::vec3& shift) {
  // Turned as pose refinement turns its candidates (about the centre, in the camera frame).
  lf::Pose out = pose;
  const float length = glm::length(turn);
  if (length > 0.0f) {
    const glm::vec3 centre_cam = pose.rotation * info.centre + pose.translation;
    out = recog::rotate_about(pose, turn / length,
                              length * glm::radians(kAroundDegrees) / 1.7320508f, centre_cam);
  }
  out.translation += shift * (kAroundShift * info.object_radius / 1.7320508f);
  return out;
}

struct Timings {
  std::vector<double> ms;  // one entry per view, or per batch
  double seconds = 0.0;    // all of them
};

// Renders every view (or batch) once, timing each; nullopt (said why) when one fails.
std::optional<Timings> time_views(RenderBackend& renderer, const lf::Intrinsics& k,
                                  std::span<const lf::Pose> poses, const BenchRenderArgs& a) {
  std::vector<std::uint8_t> rgb(k.pixels() * 3);
  std::vector<float> depth(k.pixels());
  std::vector<std::uint8_t> mask(k.pixels());
  // Warm-up: page in the maps (and compile the GPU's shaders); a failure here would make
  // every timing meaningless.
  for (unsigned v = 0; v < std::min(a.views, 10u); ++v) {
    if (auto ok = renderer.render(k, poses[v], a.mode, {rgb, depth, mask}); !ok) {
      std::cerr << "lfr bench render: " << lf::message(ok.error()) << '\n';
      return std::nullopt;
    }
  }
  std::vector<double> ms;
  ms.reserve(a.views);
  // Batched: the analysis-by-synthesis call, K candidates (views in a row: with --around, near
  // one another) compared with the first view (rendered up front); each entry of `ms` is one
  // batch.
  const unsigned per = std::max(a.batch, 1u);
  std::vector<std::uint8_t> seen_rgb(rgb.size());
  std::vector<float> seen_depth(depth.size());
  if (a.batch > 0) {
    if (auto ok = renderer.render(k, poses.front(), a.mode, {seen_rgb, seen_depth, {}}); !ok) {
      std::cerr << "lfr bench render: the view to compare with: " << lf::message(ok.error())
                << '\n';
      return std::nullopt;
    }
  }
  std::vector<lf::Dissimilarity> scores(per);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t first = 0; first + per <= poses.size(); first += per) {
    const auto t0 = std::chrono::steady_clock::now();
    // Every call checked: a failed render is no timing (a branch costs nothing beside it).
    const auto done = a.batch == 0
                          ? renderer.render(k, poses[first], a.mode, {rgb, depth, mask})
                          : renderer.render_and_compare(k, poses.subspan(first, per), a.mode,
                                                        {seen_rgb, seen_depth, {}}, scores);
    if (!done) {
      std::cerr << "lfr bench render: view " << first << ": " << lf::message(done.error()) << '\n';
      return std::nullopt;
    }
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  Timings out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.ms = std::move(ms);
  return out;
}

int run_bench_render(const BenchRenderArgs& a) {
  lf::RenderSettings settings;
  settings.threads = a.threads;
  settings.warp = a.mode == lf::RenderMode::warp;  // its levels of detail are made only for it
  lf::GlesRendererOptions capacity{a.size.width, a.size.height, std::max(a.batch, 1u)};
  capacity.depth_blocks = !a.decoded_maps;
  capacity.colour_blocks_in_shader = a.colour_in_shader;
  capacity.modes = lf::mode_bit(a.mode);  // the one program it times (the others' cost memory)
  auto opened = open_light_field(a.lf, a.backend, settings, capacity, "lfr bench render");
  if (!opened) {
    return 1;
  }
  auto& renderer = opened->renderer;
  const auto& info = opened->file->info();
  // Views prepared up front so that only rendering is timed. With --around, each group's
  // first view is random and the others are the object moved about its centre from it, as
  // refinement's candidates are: the warp keeps the depth maps it made between them.
  RandomViews views(a.seed);
  std::mt19937_64 rng(a.seed ^ 0x9E3779B97F4A7C15u);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<lf::Pose> poses;
  for (unsigned v = 0; v < a.views; ++v) {
    if (v % a.around == 0) {
      poses.push_back(views.next(info, a.distance));
      continue;
    }
    poses.push_back(moved_about_centre(poses[v - v % a.around], info,
                                       {unit(rng), unit(rng), unit(rng)},
                                       {unit(rng), unit(rng), unit(rng)}));
  }
  const lf::Intrinsics k = framing_intrinsics(info, poses.front(), a.size.width, a.size.height);
  auto timed = time_views(renderer, k, poses, a);
  if (!timed) {
    return 1;
  }
  auto& ms = timed->ms;
  const unsigned per = std::max(a.batch, 1u);
  const std::string size = std::to_string(a.size.width) + "x" + std::to_string(a.size.height);
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  const double p99 = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  const double fps = double(ms.size() * per) / timed->seconds;
  const double file_mb = double(opened->file->file_bytes()) / (1024.0 * 1024.0);
  if (a.json) {
    nlohmann::ordered_json j = {{"backend", renderer.name()},
                                {"gl", renderer.gl()},
                                {"fallback", renderer.fallback()},
                                {"mode", lf::name(a.mode)},
                                {"batch", a.batch},
                                {"around", a.around},
                                {"fps", fps},
                                {"ms_median", median},
                                {"ms_p99", p99},
                                {"views", a.views},
                                {"threads", a.threads},
                                {"size", size},
                                {"cameras", info.cameras},
                                {"resolution", info.resolution},
                                {"codec", lf::name(info.codec)},
                                {"decoded_maps", a.decoded_maps},
                                {"colour_in_shader", a.colour_in_shader},
                                {"file_mb", file_mb},
                                {"open_s", opened->open_s},
                                {"create_s", opened->create_s},
                                {"resident_mb_before", opened->resident_mb_before},
                                {"resident_mb_after", opened->resident_mb_after},
                                {"resident_mb_gl_context", renderer.gl_context_mb()},
                                {"resident_mb_light_field", opened->light_field_mb()}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << lf::name(a.mode) << " " << size << " on " << renderer.name();
    if (renderer.backend() == Backend::cpu) {
      std::cout << ", " << a.threads << " thread(s)";
    } else {
      std::cout << " (" << renderer.gl() << ")";
    }
    std::cout << ", " << info.cameras << " cameras";
    if (a.batch > 0) {
      std::cout << ", batches of " << a.batch << " compared";
    }
    std::cout << ": " << fps << " views/s, median " << median << " ms, p99 " << p99 << " ms"
              << (a.batch > 0 ? " per batch\n" : "\n");
    std::cout << "start: opened in " << opened->open_s << " s, renderer created in "
              << opened->create_s << " s; resident " << opened->resident_mb_before << " -> "
              << opened->resident_mb_after << " MB: " << opened->light_field_mb()
              << " MB for the light field (" << lf::name(info.codec) << " file " << file_mb
              << " MB), " << renderer.gl_context_mb() << " MB for the GL context\n";
  }
  return 0;
}

}  // namespace

Command add_bench_render_command(CLI::App& bench) {
  auto args = std::make_shared<BenchRenderArgs>();
  CLI::App* render =
      bench.add_subcommand("render", "Light-field rendering speed over random views");
  render->add_option("--lf", args->lf, "Light field file")->required();
  add_size_option(*render, "--size", args->size, "Image size");
  add_enum_option(*render, "--mode", args->mode, "Rendering");
  add_backend_option(*render, args->backend);
  render->add_option("--threads", args->threads, "Rendering threads (CPU backend)")
      ->check(CLI::Range(1u, 256u))
      ->capture_default_str();
  render->add_option("--views", args->views, "Random views to time (at least 200)")
      ->check(CLI::Range(200u, 1000000u))
      ->capture_default_str();
  render->add_option("--distance", args->distance, "Viewpoint distance in camera-sphere radii")
      ->check(CLI::Range(1.0f, 100.0f))
      ->capture_default_str();
  render->add_option("--seed", args->seed, "Seed of the random views")->capture_default_str();
  render
      ->add_option("--batch", args->batch,
                   "Render K candidates per call and compare each with a view (0: single views)")
      ->check(CLI::Range(0u, 100u))
      ->capture_default_str();
  render
      ->add_option("--around", args->around,
                   "Views in groups of N around one random view (the object turned by up to 3 "
                   "degrees and moved by up to 5 % of its radius, as refinement's candidates are)")
      ->check(CLI::Range(1u, 1000u))
      ->capture_default_str();
  render->add_flag(
      "--decoded-maps", args->decoded_maps,
      "Decode bc1_bc4's maps at start instead of sampling its blocks where they are stored "
      "(5 bytes a texel in memory, not 1; GLES: the depth codes uploaded)");
  render->add_flag("--colour-in-shader", args->colour_in_shader,
                   "GLES: decode etc2_eac's ETC2 colour blocks in the shader instead of sampling "
                   "them as the driver's ETC2 (a quarter of the memory where the driver expands "
                   "ETC2 to RGBA8, as llvmpipe and desktop GPUs do)");
  render->add_flag("--json", args->json, "Print one JSON object");
  return {render, [args] { return run_bench_render(*args); }};
}

}  // namespace lfr::tools
