// lfr bench sift: lfr's SIFT against OpenCV's on the same image, one thread unless asked
// (then both sides get the same number), both timed in the same run (alternating, so drifts
// in clock or load hit both), medians of many runs.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "cli_options.hpp"
#include "command.hpp"
#include "median.hpp"
#include "sift_runs.hpp"

namespace lfr::tools {
namespace {

struct BenchSiftArgs {
  std::string image;
  ImageSize size;  // 0x0: the image's own
  unsigned runs = 30;
  bool upsample = false;
  int threads = 1;
  bool json = false;
};

int run_bench_sift(const BenchSiftArgs& a) {
  cv::Mat grey = load_grey(a.image);
  if (grey.empty()) {
    std::cerr << "lfr bench sift: cannot read " << a.image << " as an image\n";
    return 1;
  }
  cv::setNumThreads(a.threads);
  if (a.size.width > 0) {
    cv::Mat resized;
    cv::resize(grey, resized, cv::Size(int(a.size.width), int(a.size.height)), 0, 0,
               cv::INTER_AREA);
    grey = resized;
  }
  recog::SiftOptions options;
  options.upsample = a.upsample;
  options.threads = a.threads;
  auto ours = recog::Sift::create(static_cast<std::uint32_t>(grey.cols),
                                  static_cast<std::uint32_t>(grey.rows), 50000, options);
  if (!ours) {
    std::cerr << "lfr bench sift: " << recog::message(ours.error()) << '\n';
    return 1;
  }
  const recog::GreyView<std::uint8_t> view{grey.data, static_cast<std::uint32_t>(grey.cols),
                                           static_cast<std::uint32_t>(grey.rows), grey.step[0]};
  auto theirs = cv::SIFT::create();
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  std::vector<double> ours_ms;
  std::vector<double> opencv_ms;
  std::size_t ours_keypoints = 0;
  // One untimed round each: first-touch page faults and OpenCV's lazy initialisation.
  for (unsigned r = 0; r <= a.runs; ++r) {
    auto t0 = std::chrono::steady_clock::now();
    const auto stats = ours->extract(view);
    auto t1 = std::chrono::steady_clock::now();
    if (!stats) {
      std::cerr << "lfr bench sift: " << recog::message(stats.error()) << '\n';
      return 1;
    }
    ours_keypoints = stats->keypoints;
    keypoints.clear();
    auto t2 = std::chrono::steady_clock::now();
    theirs->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
    auto t3 = std::chrono::steady_clock::now();
    if (r > 0) {
      ours_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      opencv_ms.push_back(std::chrono::duration<double, std::milli>(t3 - t2).count());
    }
  }
  const double ours_median = median(ours_ms);
  const double opencv_median = median(opencv_ms);
  const std::string measured = std::to_string(grey.cols) + "x" + std::to_string(grey.rows);
  if (a.json) {
    const nlohmann::ordered_json j = {{"size", measured},
                                      {"ours_ms", ours_median},
                                      {"opencv_ms", opencv_median},
                                      {"ratio", opencv_median / ours_median},
                                      {"ours_keypoints", ours_keypoints},
                                      {"opencv_keypoints", keypoints.size()},
                                      {"upsample", a.upsample},
                                      {"runs", a.runs},
                                      {"threads", a.threads},
                                      {"opencv", CV_VERSION},
                                      {"cpu", cpu_name()}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << std::fixed << std::setprecision(2) << measured << (a.upsample ? " upsampled" : "")
              << ": ours " << ours_median << " ms (" << ours_keypoints << " keypoints), OpenCV "
              << CV_VERSION << " " << opencv_median << " ms (" << keypoints.size()
              << " keypoints): " << opencv_median / ours_median << "x; medians of " << a.runs
              << " runs, " << a.threads << (a.threads == 1 ? " thread" : " threads") << " each\n";
  }
  return 0;
}

}  // namespace

Command add_bench_sift_command(CLI::App& bench) {
  auto args = std::make_shared<BenchSiftArgs>();
  CLI::App* sift =
      bench.add_subcommand("sift", "lfr's SIFT against OpenCV's on the same image, same threads");
  sift->add_option("--image", args->image, "Image file (read as grey)")->required();
  add_size_option(*sift, "--size", args->size, "Resize first (area interpolation)", 16, 8192);
  sift->add_option("--runs", args->runs, "Timed runs of each")
      ->check(CLI::Range(5u, 100000u))
      ->capture_default_str();
  sift->add_flag("--upsample", args->upsample,
                 "Ours with the upsampled first octave (Lowe's full method; OpenCV always has it)");
  sift->add_option("--threads", args->threads, "Threads for each side (ours and OpenCV's)")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  sift->add_flag("--json", args->json, "Print one JSON object");
  return {sift, [args] { return run_bench_sift(*args); }};
}

}  // namespace lfr::tools
