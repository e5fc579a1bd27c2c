// lfr pose: class and 6-DoF pose of an object in one camera frame, by analysis by synthesis
// against the database's light fields.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli_options.hpp"
#include "command.hpp"
#include "lfr/platform/steady_clock.hpp"
#include "recogniser_setup.hpp"

namespace lfr::tools {
namespace {

struct PoseArgs {
  std::string db;
  std::vector<std::string> light_fields;
  std::string image;
  std::string depth;
  float depth_scale = 1000.0f;  // depth units per metre (millimetres)
  std::optional<std::array<float, 4>> k;
  std::optional<std::array<float, 4>> roi;
  std::string class_name;
  double deadline_ms = 1000.0;
  std::string render_out;
  Backend backend = Backend::cpu;
  bool json = false;
};

nlohmann::ordered_json pose_json(const recog::Recognition& r, const recog::ObjectDatabase& db) {
  nlohmann::ordered_json rotation = nlohmann::ordered_json::array();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      rotation.push_back(r.pose.rotation[col][row]);
    }
  }
  nlohmann::ordered_json candidates = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < r.candidate_count; ++i) {
    const auto& c = r.candidates[i];
    candidates.push_back({{"class", db.objects()[c.class_id].name},
                          {"prestage", c.prestage},
                          {"score", std::isfinite(c.score) ? c.score : -1.0}});
  }
  const bool found = r.status == recog::RecognitionStatus::converged ||
                     r.status == recog::RecognitionStatus::deadline;
  return {{"class", found ? db.objects()[r.class_id].name : std::string()},
          {"R", rotation},
          {"t", {r.pose.translation.x, r.pose.translation.y, r.pose.translation.z}},
          {"score", found ? r.score : -1.0},
          {"iterations", r.iterations},
          {"ms", r.ms.total},
          {"status", std::string(recog::name(r.status))},
          {"init", std::string(recog::name(r.init))},
          {"pnp_inliers", r.pnp_inliers},
          {"roi", {r.roi.x, r.roi.y, r.roi.width, r.roi.height}},
          {"candidates", candidates},
          {"stages", stages_json(r.ms)}};
}

bool write_overlay(const std::string& path, const cv::Mat& rgb, const lf::Intrinsics& k,
                   const recog::Recognition& r, LoadedRecogniser& loaded) {
  draw_recognition(std::span(rgb.data, rgb.total() * 3), k, r, loaded);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return cv::imwrite(path, bgr);
}

int run_pose(const PoseArgs& a) {
  cv::Mat bgr = cv::imread(a.image, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    std::cerr << "lfr pose: cannot read " << a.image << '\n';
    return 1;
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  std::vector<float> depth;
  if (!a.depth.empty()) {
    cv::Mat d = cv::imread(a.depth, cv::IMREAD_ANYDEPTH);
    if (d.empty() || d.type() != CV_16UC1 || d.cols != rgb.cols || d.rows != rgb.rows) {
      std::cerr << "lfr pose: " << a.depth << " is not a 16-bit depth image of the frame's size\n";
      return 1;
    }
    depth.resize(d.total());
    for (std::size_t i = 0; i < depth.size(); ++i) {
      depth[i] = static_cast<float>(d.ptr<std::uint16_t>()[i]) / a.depth_scale;
    }
  }
  lf::Intrinsics k;
  k.width = static_cast<std::uint32_t>(rgb.cols);
  k.height = static_cast<std::uint32_t>(rgb.rows);
  if (a.k) {
    k.fx = (*a.k)[0];
    k.fy = (*a.k)[1];
    k.cx = (*a.k)[2];
    k.cy = (*a.k)[3];
  }
  recog::RecogniserConfig config;
  config.max_width = std::max(16U, k.width);
  config.max_height = std::max(16U, k.height);
  SteadyClock clock;
  auto loaded = load_recogniser(a.db, a.light_fields, a.backend, config, clock, "lfr pose");
  if (!loaded) {
    std::cerr << loaded.error() << '\n';
    return 1;
  }
  recog::RecogniserFrame frame;
  frame.k = k;
  frame.rgb = std::span(rgb.data, rgb.total() * 3);
  frame.depth = depth;
  if (a.roi) {
    frame.roi =
        recog::Roi{static_cast<std::int32_t>((*a.roi)[0]), static_cast<std::int32_t>((*a.roi)[1]),
                   static_cast<std::int32_t>((*a.roi)[2]), static_cast<std::int32_t>((*a.roi)[3])};
  }
  if (!a.class_name.empty()) {
    frame.class_hint = loaded->database->find_object(a.class_name);
    if (frame.class_hint < 0) {
      std::cerr << "lfr pose: --class: the database holds no object '" << a.class_name << "'\n";
      return 1;
    }
  }
  const auto budget = std::chrono::duration_cast<Duration>(
      std::chrono::duration<double, std::milli>(a.deadline_ms));
  const recog::Recognition r = loaded->recogniser->recognise(frame, Deadline::after(clock, budget));
  if (r.status == recog::RecognitionStatus::invalid_input) {
    std::cerr << "lfr pose: the frame was refused (" << recog::message(r.status)
              << "): check --K, --roi and the image sizes\n";
    return 1;
  }
  nlohmann::ordered_json j = pose_json(r, *loaded->database);
  j["backend"] = loaded->backend_name();
  if (!a.render_out.empty() && r.status != recog::RecognitionStatus::no_match &&
      !write_overlay(a.render_out, rgb.clone(), k, r, *loaded)) {
    std::cerr << "lfr pose: cannot write " << a.render_out << '\n';
    return 1;
  }
  if (a.json) {
    std::cout << j.dump() << '\n';
  } else {
    std::cout << recog::name(r.status) << ": " << j["class"].get<std::string>() << " at t = ("
              << r.pose.translation.x << ", " << r.pose.translation.y << ", "
              << r.pose.translation.z << ") m, score " << r.score << ", " << r.iterations
              << " iterations, " << r.ms.total << " ms\n";
  }
  return r.status == recog::RecognitionStatus::no_match ? 3 : 0;
}

}  // namespace

Command add_pose_command(CLI::App& lfr) {
  auto args = std::make_shared<PoseArgs>();
  CLI::App* app = lfr.add_subcommand(
      "pose", "Class and 6-DoF pose of the object in a camera frame (analysis by synthesis)");
  app->add_option("--db", args->db, "Object database (lfr train)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--lf", args->light_fields, "The database's light fields (all of them)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--image", args->image, "Colour image (PNG, JPEG)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--depth", args->depth, "Depth image (16-bit PNG) registered to the colour")
      ->check(CLI::ExistingFile);
  app->add_option("--depth-scale", args->depth_scale, "Depth units per metre")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_numbers_option<4>(*app, "--K", args->k, "Intrinsics fx,fy,cx,cy in pixels",
                        "fx,fy,cx,cy in pixels with positive focal lengths",
                        [](const std::array<float, 4>& k) { return k[0] > 0.0f && k[1] > 0.0f; })
      ->required();
  add_numbers_option<4>(*app, "--roi", args->roi, "The object's box x,y,w,h in pixels",
                        "x,y,w,h with a positive width and height",
                        [](const std::array<float, 4>& r) { return r[2] >= 1.0f && r[3] >= 1.0f; });
  app->add_option("--class", args->class_name, "The object's class, when known");
  app->add_option("--deadline-ms", args->deadline_ms, "The frame's time budget")
      ->check(CLI::Range(0.0, 600000.0))
      ->capture_default_str();
  app->add_option("--render-out", args->render_out,
                  "PNG of the frame with the estimated pose drawn on it");
  add_backend_option(*app, args->backend);
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_pose(*args); }};
}

}  // namespace lfr::tools
