// lfr lf-quality: how close light-field views come to the mesh itself, over random views.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

#include "cli_options.hpp"
#include "cli_values.hpp"
#include "command.hpp"
#include "lfr/lf/offline/mesh_renderer.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "mesh_loader.hpp"
#include "render_backend.hpp"

namespace lfr::tools {
namespace {

struct QualityArgs {
  std::string model;
  float scale = 1.0f;
  std::string lf;
  unsigned views = 20;
  lf::RenderMode mode = lf::RenderMode::fast;
  Backend backend = Backend::cpu;
  ImageSize size{128, 128};
  float distance = 2.0f;
  int gt_samples = 2;
  std::uint64_t seed = 1;
  std::string picture;
  bool json = false;
};

using Image = lf::ViewImage;

struct Comparison {
  double psnr_db;           // over pixels either image covers
  double psnr_interior_db;  // over pixels both cover: colour error without silhouette error
  double iou;
  std::size_t only_a;  // pixels only the first image covers
  std::size_t only_b;
};

double psnr(double se, std::size_t samples) {
  if (samples == 0) {
    return 99.0;
  }
  const double mse = se / double(samples);
  return mse > 0.0 ? std::min(99.0, 10.0 * std::log10(255.0 * 255.0 / mse)) : 99.0;
}

// PSNR over the pixels that either image covers; IoU of the two coverage masks.
Comparison compare(const Image& a, const Image& b) {
  double se = 0.0;
  double se_both = 0.0;
  std::size_t n = 0;
  std::size_t both = 0;
  std::size_t only_a = 0;
  std::size_t only_b = 0;
  for (std::size_t i = 0; i < a.mask.size(); ++i) {
    const bool in_a = a.mask[i] != 0;
    const bool in_b = b.mask[i] != 0;
    if (!in_a && !in_b) {
      continue;
    }
    both += in_a && in_b ? 1 : 0;
    only_a += in_a && !in_b ? 1 : 0;
    only_b += in_b && !in_a ? 1 : 0;
    ++n;
    for (std::size_t c = 0; c < 3; ++c) {
      const double d = double(a.rgb[i * 3 + c]) - double(b.rgb[i * 3 + c]);
      se += d * d;
      se_both += in_a && in_b ? d * d : 0.0;
    }
  }
  if (n == 0) {
    return {99.0, 99.0, 1.0, 0, 0};
  }
  return {psnr(se, n * 3), psnr(se_both, both * 3), double(both) / double(n), only_a, only_b};
}

cv::Mat to_bgr(const Image& im, std::uint32_t w, std::uint32_t h) {
  cv::Mat rgb(int(h), int(w), CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

// Ground truth, then every mode the backend renders, side by side: the first view, as a
// picture.
bool write_picture(RenderBackend& renderer, const lf::Intrinsics& k, const lf::Pose& pose,
                   const Image& truth, const std::string& path) {
  std::vector<cv::Mat> row = {to_bgr(truth, k.width, k.height)};
  for (const lf::RenderMode m : lf::kAllRenderModes) {
    Image other(k.pixels());
    auto ok = renderer.render(k, pose, m, other.buffers());
    if (!ok && ok.error() == lf::Error::unsupported_mode) {
      continue;  // not on this backend: left out of the row
    }
    if (!ok) {
      std::cerr << "lfr lf-quality: the picture's " << lf::name(m)
                << " view: " << lf::message(ok.error()) << '\n';
      return false;
    }
    row.push_back(to_bgr(other, k.width, k.height));
  }
  cv::Mat picture;
  cv::hconcat(row, picture);
  if (!cv::imwrite(path, picture)) {
    std::cerr << "lfr lf-quality: cannot write " << path << '\n';
    return false;
  }
  return true;
}

// Every view compared with the ground truth, summed.
struct QualityTotals {
  std::vector<double> psnrs;
  double interior_sum = 0.0;
  std::size_t only_truth = 0;
  std::size_t only_lf = 0;
  double iou_sum = 0.0;
  double ms_sum = 0.0;
};

std::optional<QualityTotals> compare_views(RenderBackend& renderer, const lf::MeshRenderer& truth,
                                           const lf::LightFieldInfo& info, const QualityArgs& a) {
  RandomViews views(a.seed);
  QualityTotals sum;
  for (unsigned v = 0; v < a.views; ++v) {
    const lf::Pose pose = views.next(info, a.distance);
    const lf::Intrinsics k = framing_intrinsics(info, pose, a.size.width, a.size.height);
    Image gt(k.pixels());
    Image view(k.pixels());
    if (!truth.render(k, pose, gt.buffers(), a.gt_samples)) {
      std::cerr << "lfr lf-quality: ground-truth render failed\n";
      return std::nullopt;
    }
    const auto start = std::chrono::steady_clock::now();
    if (auto ok = renderer.render(k, pose, a.mode, view.buffers()); !ok) {
      std::cerr << "lfr lf-quality: view " << v << ": " << lf::message(ok.error()) << '\n';
      return std::nullopt;
    }
    sum.ms_sum +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const Comparison c = compare(gt, view);
    sum.psnrs.push_back(c.psnr_db);
    sum.iou_sum += c.iou;
    sum.interior_sum += c.psnr_interior_db;
    sum.only_truth += c.only_a;
    sum.only_lf += c.only_b;
    if (v == 0 && !a.picture.empty() && !write_picture(renderer, k, pose, gt, a.picture)) {
      return std::nullopt;
    }
  }
  return sum;
}

int run_quality(const QualityArgs& a) {
  auto mesh = load_mesh(a.model, a.scale);
  if (!mesh) {
    std::cerr << "lfr lf-quality: " << mesh.error() << '\n';
    return 1;
  }
  // Views are framed at --size, the capacity the GLES backend is made for.
  auto opened =
      open_light_field(a.lf, a.backend, {}, {a.size.width, a.size.height, 1}, "lfr lf-quality");
  if (!opened) {
    return 1;
  }
  auto& renderer = opened->renderer;
  const auto& info = opened->file->info();
  const auto bounds = mesh->bounding_sphere();
  if (glm::distance(bounds.centre, info.centre) > 0.01f * info.object_radius ||
      std::abs(bounds.radius - info.object_radius) > 0.01f * info.object_radius) {
    std::cerr << "lfr lf-quality: the model (radius " << bounds.radius
              << " m) is not the one the light "
              << "field was acquired from (radius " << info.object_radius << " m); check --scale\n";
    return 1;
  }
  const lf::MeshRenderer truth(*mesh);
  const auto sum = compare_views(renderer, truth, info, a);
  if (!sum) {
    return 1;
  }
  double mean = 0.0;
  for (double p : sum->psnrs) {
    mean += p;
  }
  mean /= double(sum->psnrs.size());
  std::vector<double> sorted = sum->psnrs;
  std::sort(sorted.begin(), sorted.end());
  const double iou = sum->iou_sum / double(a.views);
  if (a.json) {
    nlohmann::ordered_json j = {
        {"mode", lf::name(a.mode)},
        {"backend", renderer.name()},
        {"gl", renderer.gl()},
        {"fallback", renderer.fallback()},
        {"views", a.views},
        {"psnr_db_mean", mean},
        {"psnr_db_min", sorted.front()},
        {"psnr_db_median", sorted[sorted.size() / 2]},
        {"psnr_db_interior_mean", sum->interior_sum / double(a.views)},
        {"coverage_iou", iou},
        {"pixels_only_in_truth", sum->only_truth},
        {"pixels_only_in_view", sum->only_lf},
        {"ms_per_view", sum->ms_sum / double(a.views)},
        {"size", std::to_string(a.size.width) + "x" + std::to_string(a.size.height)},
        {"cameras", info.cameras},
        {"resolution", info.resolution}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << lf::name(a.mode) << ": PSNR " << mean << " dB mean, " << sorted.front()
              << " dB worst over " << a.views << " views; coverage IoU " << iou << '\n';
  }
  return 0;
}

}  // namespace

Command add_lf_quality_command(CLI::App& lfr) {
  auto args = std::make_shared<QualityArgs>();
  CLI::App* app = lfr.add_subcommand(
      "lf-quality", "Compare light-field views with direct renders of the mesh over random views");
  app->add_option("--model", args->model, "The mesh the light field was acquired from")->required();
  app->add_option("--scale", args->scale, "Metres per model unit (as given to acquire)")
      ->capture_default_str();
  app->add_option("--lf", args->lf, "Light field file")->required();
  app->add_option("--views", args->views, "Number of random viewpoints")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  add_enum_option(*app, "--mode", args->mode, "Rendering");
  add_backend_option(*app, args->backend);
  add_size_option(*app, "--size", args->size, "Image size");
  app->add_option("--distance", args->distance, "Viewpoint distance in camera-sphere radii")
      ->check(CLI::Range(1.0f, 100.0f))
      ->capture_default_str();
  app->add_option("--gt-samples", args->gt_samples, "Ground truth: samples per pixel per axis")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the random viewpoints")->capture_default_str();
  app->add_option(
      "--picture", args->picture,
      "PNG of the first view: truth, then naive, paper, fast, warp (those the backend renders)");
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_quality(*args); }};
}

}  // namespace lfr::tools
