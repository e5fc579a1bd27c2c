// lfr eval sift: lfr's SIFT against the references: David Lowe's own keypoints for
// box.pgm, the graffiti pair under its ground-truth homography, and verified inliers on
// box -> box_in_scene and roofs1 -> roofs2, with OpenCV's cv::SIFT through the same matcher
// and verification side by side.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "command.hpp"
#include "lfr/recog/match/pose_clusters.hpp"
#include "sift_runs.hpp"

namespace lfr::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr float kRatio = 0.8f;
// Lowe's keypoints are found again within 1.5 px and 20 % of their scale.
constexpr float kLoweRadius = 1.5f;
constexpr float kLoweScale = 0.2f;
// Graffiti correspondences: position under H within 2.5 px, scale within half an octave of
// the homography's local scale.
constexpr double kGrafRadius = 2.5;
constexpr double kGrafOctaves = 0.5;

struct EvalSiftArgs {
  std::string dir;
  std::string png;
  bool json = false;
};

struct LoweKeypoint {
  float x, y, sigma, orientation;
};

// box.sift: "N 128", then per keypoint "row col scale orientation" and 128 integers.
std::optional<std::vector<LoweKeypoint>> read_lowe(const fs::path& path, std::string& error) {
  std::ifstream in(path);
  std::size_t n = 0;
  int length = 0;
  if (!(in >> n >> length) || length != 128 || n > 1000000) {
    error = "expected a header 'N 128'";
    return std::nullopt;
  }
  std::vector<LoweKeypoint> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    LoweKeypoint& k = out[i];
    if (!(in >> k.y >> k.x >> k.sigma >> k.orientation)) {
      error = "keypoint " + std::to_string(i) + " is cut short";
      return std::nullopt;
    }
    for (int b = 0; b < 128; ++b) {
      int v = 0;
      if (!(in >> v) || v < 0 || v > 255) {
        error = "descriptor " + std::to_string(i) + " is cut short or out of range";
        return std::nullopt;
      }
    }
  }
  return out;
}

bool near_lowe(const LoweKeypoint& l, const recog::Keypoint& k) {
  return std::hypot(k.x - l.x, k.y - l.y) <= kLoweRadius &&
         std::fabs(k.sigma - l.sigma) <= kLoweScale * l.sigma;
}

json lowe_box(const std::vector<LoweKeypoint>& lowe, const SiftFeatures& ours) {
  std::size_t found = 0;
  for (const auto& l : lowe) {
    found += std::any_of(ours.keypoints.begin(), ours.keypoints.end(),
                         [&](const recog::Keypoint& k) { return near_lowe(l, k); })
                 ? 1U
                 : 0U;
  }
  std::size_t his = 0;
  for (const auto& k : ours.keypoints) {
    his += std::any_of(lowe.begin(), lowe.end(),
                       [&](const LoweKeypoint& l) { return near_lowe(l, k); })
               ? 1U
               : 0U;
  }
  return {{"recall", lowe.empty() ? 0.0 : double(found) / double(lowe.size())},
          {"precision", ours.keypoints.empty() ? 0.0 : double(his) / double(ours.keypoints.size())},
          {"keypoints", ours.keypoints.size()},
          {"lowe_keypoints", lowe.size()}};
}

struct Homography {
  cv::Matx33d h;
  cv::Matx33d inverse;
};

cv::Point2d apply(const cv::Matx33d& h, double x, double y) {
  const cv::Vec3d p = h * cv::Vec3d(x, y, 1.0);
  return {p[0] / p[2], p[1] / p[2]};
}

// sqrt |det| of the homography's Jacobian at (x, y): how much it scales lengths there.
double local_scale(const cv::Matx33d& h, double x, double y) {
  const double w = h(2, 0) * x + h(2, 1) * y + h(2, 2);
  const cv::Point2d p = apply(h, x, y);
  const double j00 = (h(0, 0) - p.x * h(2, 0)) / w;
  const double j01 = (h(0, 1) - p.x * h(2, 1)) / w;
  const double j10 = (h(1, 0) - p.y * h(2, 0)) / w;
  const double j11 = (h(1, 1) - p.y * h(2, 1)) / w;
  return std::sqrt(std::fabs(j00 * j11 - j01 * j10));
}

bool corresponds(const Homography& h, const recog::Keypoint& a, const recog::Keypoint& b) {
  const cv::Point2d p = apply(h.h, a.x, a.y);
  if (std::hypot(p.x - b.x, p.y - b.y) > kGrafRadius) {
    return false;
  }
  const double expected_sigma = a.sigma * local_scale(h.h, a.x, a.y);
  return std::fabs(std::log2(b.sigma / expected_sigma)) <= kGrafOctaves;
}

bool inside(const cv::Point2d& p, const cv::Mat& image) {
  return p.x >= 0 && p.y >= 0 && p.x <= image.cols - 1 && p.y <= image.rows - 1;
}

// Repeatability and matching score (Mikolajczyk et al. 2005, with the position and scale
// criteria above) over the keypoints of the part both images see.
json graffiti(const SiftFeatures& a, const cv::Mat& image_a, const SiftFeatures& b,
              const cv::Mat& image_b, const Homography& h) {
  SiftFeatures common_a;
  SiftFeatures common_b;
  for (std::size_t i = 0; i < a.keypoints.size(); ++i) {
    if (inside(apply(h.h, a.keypoints[i].x, a.keypoints[i].y), image_b)) {
      common_a.keypoints.push_back(a.keypoints[i]);
      common_a.descriptors.push_back(a.descriptors[i]);
    }
  }
  for (std::size_t i = 0; i < b.keypoints.size(); ++i) {
    if (inside(apply(h.inverse, b.keypoints[i].x, b.keypoints[i].y), image_a)) {
      common_b.keypoints.push_back(b.keypoints[i]);
      common_b.descriptors.push_back(b.descriptors[i]);
    }
  }
  const double denominator = double(
      std::max<std::size_t>(1, std::min(common_a.keypoints.size(), common_b.keypoints.size())));
  std::size_t repeated = 0;
  for (const auto& ka : common_a.keypoints) {
    repeated += std::any_of(common_b.keypoints.begin(), common_b.keypoints.end(),
                            [&](const recog::Keypoint& kb) { return corresponds(h, ka, kb); })
                    ? 1U
                    : 0U;
  }
  std::size_t matches = 0;
  std::size_t correct = 0;
  if (auto database = database_of(common_b, image_b.cols, image_b.rows)) {
    for (const auto& m : ratio_matches(common_a, *database, kRatio)) {
      ++matches;
      correct += corresponds(h, common_a.keypoints[m.query], database->keypoint(m.entry)) ? 1U : 0U;
    }
  }
  return {{"keypoints", a.keypoints.size()},
          {"keypoints_common", common_a.keypoints.size()},
          {"repeatability", double(repeated) / denominator},
          {"matching_score", double(correct) / denominator},
          {"matches", matches},
          {"correct_matches", correct}};
}

struct Verified {
  std::size_t inliers = 0;
  std::vector<cv::DMatch> shown;  // the best hypothesis's inliers, for the picture
};

// Object (database) -> scene (query): ratio-test matches, then Hough clusters and affine
// verification; the best hypothesis's inlier count.
Verified verify(const SiftFeatures& object, const cv::Mat& object_image,
                const SiftFeatures& scene) {
  Verified v;
  auto database = database_of(object, object_image.cols, object_image.rows);
  if (!database) {
    return v;
  }
  const auto matches = ratio_matches(scene, *database, kRatio);
  recog::PoseClusterCapacity capacity;
  capacity.max_matches = std::max<std::size_t>(matches.size(), 1);
  auto clusters = recog::PoseClusters::create({}, capacity);
  if (!clusters) {
    return v;
  }
  std::array<recog::PoseHypothesis, 8> hypotheses{};
  const auto found = clusters->verify(scene.keypoints, matches, *database, hypotheses);
  if (!found || *found == 0) {
    return v;
  }
  v.inliers = hypotheses[0].inliers;
  for (const std::uint32_t i : clusters->inliers(hypotheses[0])) {
    v.shown.emplace_back(static_cast<int>(matches[i].entry), static_cast<int>(matches[i].query),
                         0.0f);
  }
  return v;
}

std::vector<cv::KeyPoint> cv_keypoints(const SiftFeatures& f) {
  std::vector<cv::KeyPoint> out;
  for (const auto& k : f.keypoints) {
    out.emplace_back(k.x, k.y, 2.0f * k.sigma, k.orientation * 57.29578f);
  }
  return out;
}

void draw(const fs::path& path, const cv::Mat& a, const SiftFeatures& fa, const cv::Mat& b,
          const SiftFeatures& fb, const Verified& v) {
  cv::Mat out;
  cv::drawMatches(a, cv_keypoints(fa), b, cv_keypoints(fb), v.shown, out, cv::Scalar(0, 255, 0),
                  cv::Scalar(0, 0, 255), {}, cv::DrawMatchesFlags::DEFAULT);
  cv::imwrite(path.string(), out);
}

// The reference files, every one checked for before any is read, and the images among them.
constexpr const char* kFiles[] = {"box.pgm",          "box.sift",   "box.png",
                                  "box_in_scene.png", "graf1.png",  "graf3.png",
                                  "H1to3p.xml",       "roofs1.jpg", "roofs2.jpg"};
constexpr const char* kImages[] = {"box.pgm",   "box.png",    "box_in_scene.png", "graf1.png",
                                   "graf3.png", "roofs1.jpg", "roofs2.jpg"};

// The object -> scene pairs whose verified inliers are counted, under their JSON keys.
struct ScenePair {
  const char* key;
  const char* object;
  const char* scene;
};
constexpr ScenePair kPairs[] = {{"box_scene", "box.png", "box_in_scene.png"},
                                {"roofs", "roofs1.jpg", "roofs2.jpg"}};

// The reference folder, read.
struct References {
  std::map<std::string, cv::Mat> images;  // by file name, grey
  std::vector<LoweKeypoint> lowe;         // box.sift
  Homography graf13;                      // H1to3p.xml
};

// graf1 -> graf3's ground truth: the 3x3 matrix of doubles H13 of an OpenCV XML file. Says
// why on stderr where it cannot.
std::optional<Homography> read_homography(const fs::path& path) {
  cv::FileStorage fs_h;
  cv::Mat m;
  try {
    fs_h.open(path.string(), cv::FileStorage::READ);
    fs_h["H13"] >> m;
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.rows != 3 || m.cols != 3 || m.type() != CV_64F) {
    std::cerr << "lfr eval sift: " << path.string()
              << ": expected a 3x3 matrix of doubles named H13\n";
    return std::nullopt;
  }
  Homography h;
  h.h = cv::Matx33d(m.ptr<double>());
  h.inverse = h.h.inv();
  return h;
}

// Every reference, or nothing with the first problem on stderr: a missing file before any
// is read, so that an incomplete folder is reported as such.
std::optional<References> read_references(const fs::path& dir) {
  for (const char* name : kFiles) {
    if (!fs::exists(dir / name)) {
      std::cerr << "lfr eval sift: " << (dir / name).string() << " is missing\n";
      return std::nullopt;
    }
  }
  References refs;
  for (const char* name : kImages) {
    refs.images[name] = load_grey((dir / name).string());
    if (refs.images[name].empty()) {
      std::cerr << "lfr eval sift: cannot read " << (dir / name).string() << " as an image\n";
      return std::nullopt;
    }
  }
  std::string error;
  auto lowe = read_lowe(dir / "box.sift", error);
  if (!lowe) {
    std::cerr << "lfr eval sift: " << (dir / "box.sift").string() << ": " << error << '\n';
    return std::nullopt;
  }
  refs.lowe = std::move(*lowe);
  const auto h = read_homography(dir / "H1to3p.xml");
  if (!h) {
    return std::nullopt;
  }
  refs.graf13 = *h;
  return refs;
}

// One SIFT implementation under test, by its name in the JSON.
struct Side {
  std::string name;
  std::function<SiftFeatures(const cv::Mat&)> run;
};

// Lowe's full method: the first octave on the image doubled.
recog::SiftOptions upsampled() {
  recog::SiftOptions full;
  full.upsample = true;
  return full;
}

// Ours: the default (recognition-trimmed: no upsampled octave) and Lowe's full method with
// the upsampled first octave. OpenCV always upsamples.
std::vector<Side> sides() {
  const recog::SiftOptions trimmed;
  const recog::SiftOptions full = upsampled();
  return {
      {"ours", [trimmed](const cv::Mat& m) { return run_ours(m, trimmed); }},
      {"ours_upsampled", [full](const cv::Mat& m) { return run_ours(m, full); }},
      {"opencv", [](const cv::Mat& m) { return run_opencv(m); }},
  };
}

// Lowe's keypoints come from his own doubling of the image: ours with the same one, and
// with the (default) bilinear doubling; ours trimmed and OpenCV's beside them.
void add_lowe_box(json& out, const References& refs) {
  const cv::Mat& box = refs.images.at("box.pgm");
  const recog::SiftOptions full = upsampled();
  recog::SiftOptions like_lowe = full;
  like_lowe.doubling = recog::Doubling::lowe;
  out["lowe_box"] = lowe_box(refs.lowe, run_ours(box, like_lowe));
  out["lowe_box"]["options"] = "upsampled, Lowe's doubling";
  out["lowe_box_bilinear"] = lowe_box(refs.lowe, run_ours(box, full));
  out["lowe_box_trimmed"] = lowe_box(refs.lowe, run_ours(box, recog::SiftOptions{}));
  out["lowe_box_opencv"] = lowe_box(refs.lowe, run_opencv(box));
}

// One side on the graffiti pair and on each scene pair; with --png, a picture of each pair's
// verified matches.
void add_side(json& out, const Side& side, const References& refs, const std::string& png) {
  const cv::Mat& graf1 = refs.images.at("graf1.png");
  const cv::Mat& graf3 = refs.images.at("graf3.png");
  const SiftFeatures g1 = side.run(graf1);
  const SiftFeatures g3 = side.run(graf3);
  out["graf13"][side.name] = graffiti(g1, graf1, g3, graf3, refs.graf13);
  for (const ScenePair& p : kPairs) {
    const cv::Mat& object_image = refs.images.at(p.object);
    const cv::Mat& scene_image = refs.images.at(p.scene);
    const SiftFeatures object = side.run(object_image);
    const SiftFeatures scene = side.run(scene_image);
    const Verified v = verify(object, object_image, scene);
    out[p.key][side.name + "_inliers"] = v.inliers;
    out[p.key][side.name + "_keypoints"] = {object.keypoints.size(), scene.keypoints.size()};
    if (!png.empty()) {
      fs::create_directories(png);
      draw(fs::path(png) / (std::string(p.key) + "_" + side.name + ".png"), object_image, object,
           scene_image, scene, v);
    }
  }
}

// The text report, from the JSON's figures.
void print_report(const json& out, std::size_t lowe_keypoints, const std::vector<Side>& sides,
                  const std::string& png) {
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "Lowe's box keypoints (" << lowe_keypoints << "): recall "
            << out["lowe_box"]["recall"].get<double>() << ", precision "
            << out["lowe_box"]["precision"].get<double>() << " (ours, upsampled like Lowe); recall "
            << out["lowe_box_bilinear"]["recall"].get<double>() << " (ours, bilinear doubling), "
            << out["lowe_box_trimmed"]["recall"].get<double>() << " (ours, trimmed), "
            << out["lowe_box_opencv"]["recall"].get<double>() << " (OpenCV)\n";
  std::cout << "graf1 -> graf3          repeatability  matching score  keypoints\n";
  for (const Side& side : sides) {
    const json& g = out["graf13"][side.name];
    std::cout << "  " << std::left << std::setw(20) << side.name << std::right << std::setw(15)
              << g["repeatability"].get<double>() << std::setw(16)
              << g["matching_score"].get<double>() << std::setw(11)
              << g["keypoints"].get<std::size_t>() << '\n';
  }
  for (const ScenePair& p : kPairs) {
    std::cout << p.object << " -> " << p.scene << " verified inliers:";
    for (const Side& side : sides) {
      std::cout << ' ' << side.name << ' ' << out[p.key][side.name + "_inliers"].get<std::size_t>();
    }
    std::cout << '\n';
  }
  if (!png.empty()) {
    std::cout << "pictures of the verified matches in " << png << '\n';
  }
}

int run_eval_sift(const EvalSiftArgs& args) {
  // OpenCV on one thread: the comparison stays like for like, and OpenCV's own worker
  // threads (not instrumented) would otherwise be reported by ThreadSanitizer builds.
  cv::setNumThreads(1);
  const auto refs = read_references(fs::path(args.dir));
  if (!refs) {
    return 1;
  }
  json out;
  add_lowe_box(out, *refs);
  const std::vector<Side> all_sides = sides();
  for (const Side& side : all_sides) {
    add_side(out, side, *refs, args.png);
  }
  out["ratio"] = kRatio;
  if (args.json) {
    std::cout << out.dump() << '\n';
    return 0;
  }
  print_report(out, refs->lowe.size(), all_sides, args.png);
  return 0;
}

}  // namespace

Command add_eval_sift_command(CLI::App& eval) {
  auto args = std::make_shared<EvalSiftArgs>();
  auto* sift = eval.add_subcommand(
      "sift",
      "lfr's SIFT against Lowe's keypoints, the graffiti homography and verified "
      "inliers, side by side with OpenCV's");
  sift->add_option("--dir", args->dir, "The reference folder (../shared/data/sift)")->required();
  sift->add_option("--png", args->png, "Write pictures of the verified matches to this folder");
  sift->add_flag("--json", args->json, "Print one JSON object");
  return {sift, [args] { return run_eval_sift(*args); }};
}

}  // namespace lfr::tools
