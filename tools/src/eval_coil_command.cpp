// lfr eval coil: the pre-stage on a COIL-100 folder, the paper's Table 1 and the sparse
// training configurations.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "cli_options.hpp"
#include "coil_dataset.hpp"
#include "coil_sift_eval.hpp"
#include "command.hpp"
#include "lfr/recog/match/vote_fallback.hpp"
#include "lfr/recog/prestage/histogram_prestage.hpp"
#include "lfr/recog/prestage/paper_forest.hpp"
#include "median.hpp"
#include "prestage_configs.hpp"
#include "progress_bar.hpp"

namespace lfr::tools {
namespace {

struct EvalArgs {
  std::string dir;
  std::string stage = "prestage";
  std::string method = "paper";
  std::string config = "table1";
  std::string protocol = "paper";
  recog::PrestageFeature feature = recog::PrestageFeature::object_mean;  // the paper method's
  // The paper method's readings that reproduce Table 1 best (bench/RESULTS.md).
  recog::TreeSplit split = recog::TreeSplit::two_means;
  float object_threshold = 80.0f;
  std::size_t leaf_classes = 10;  // the paper's incomplete trees (bench/RESULTS.md)
  std::size_t candidates = 10;
  std::size_t objects = 0;
  float ratio = 0.9f;
  std::size_t vote_margin = 3;
  std::string database_out;
  std::size_t budget = 0;
  int max_octaves = 0;
  bool mask = false;
  std::vector<float> tilts;
  bool upsample_query = false;
  bool json = false;
};

constexpr std::size_t kTopK[4] = {1, 3, 5, 10};

struct RowResult {
  double accuracy = 0.0;
  double nearest_centre_accuracy = 0.0;  // paper method
  double topk[4] = {};                   // improved method: recall at kTopK
  std::vector<double> yaw_error_deg;     // improved: top candidate right, its yaw's error
  std::size_t tested = 0;
  std::vector<double> classify_ms;
};

double since_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

RowResult evaluate_paper(const CoilDataset& data, const ForestConfig& config, bool heldout,
                         const EvalArgs& a) {
  const recog::PrestageFeature feature = a.feature;
  std::vector<recog::PaperTree> trees;
  std::set<std::uint16_t> trained_angles;
  for (const auto& angles : config.trees) {
    const std::set<std::uint16_t> want(angles.begin(), angles.end());
    trained_angles.insert(angles.begin(), angles.end());
    std::vector<glm::vec3> features;
    std::vector<std::uint16_t> classes;
    for (const auto& im : data.images) {
      if (want.count(im.angle) != 0) {
        features.push_back(feature_of(im, feature));
        classes.push_back(im.object);
      }
    }
    trees.push_back(recog::PaperTree::train(features, classes, a.split).value());
  }
  const auto forest = recog::PaperForest::create(std::move(trees)).value();
  RowResult r;
  std::size_t correct = 0;
  std::size_t correct_exhaustive = 0;
  for (const auto& im : data.images) {
    if (heldout && trained_angles.count(im.angle) != 0) {
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto result = forest.classify(feature_of(im, feature), a.leaf_classes);
    r.classify_ms.push_back(since_ms(t0));
    correct += result.class_id == im.object ? 1 : 0;
    correct_exhaustive +=
        forest.nearest_centre(feature_of(im, feature)).class_id == im.object ? 1U : 0U;
    ++r.tested;
  }
  r.accuracy = r.tested > 0 ? double(correct) / double(r.tested) : 0.0;
  r.nearest_centre_accuracy = r.tested > 0 ? double(correct_exhaustive) / double(r.tested) : 0.0;
  return r;
}

// The improved pre-stage learns from every training view of the row at once (it is not a
// forest: each view keeps its own histogram and yaw).
RowResult evaluate_improved(const CoilDataset& data, const ForestConfig& config, bool heldout) {
  std::set<std::uint16_t> trained_angles;
  for (const auto& angles : config.trees) {
    trained_angles.insert(angles.begin(), angles.end());
  }
  std::vector<recog::TrainingView> views;
  for (const auto& im : data.images) {
    if (trained_angles.count(im.angle) != 0) {
      views.push_back({im.histogram, im.object, im.angle});
    }
  }
  auto model = recog::HistogramPrestage::train(views).value();
  RowResult r;
  std::size_t hits[4] = {};
  std::array<recog::Candidate, 10> top{};
  for (const auto& im : data.images) {
    if (heldout && trained_angles.count(im.angle) != 0) {
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = model.classify(im.histogram, top);
    r.classify_ms.push_back(since_ms(t0));
    std::size_t rank = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (top[i].class_id == im.object) {
        rank = i;
        break;
      }
    }
    for (std::size_t k = 0; k < 4; ++k) {
      hits[k] += rank < kTopK[k] ? 1U : 0U;
    }
    if (rank == 0) {
      const int d = std::abs(int(top[0].yaw) - int(im.angle)) % 360;
      r.yaw_error_deg.push_back(double(std::min(d, 360 - d)));
    }
    ++r.tested;
  }
  for (std::size_t k = 0; k < 4; ++k) {
    r.topk[k] = r.tested > 0 ? double(hits[k]) / double(r.tested) : 0.0;
  }
  r.accuracy = r.topk[0];
  return r;
}

// Mean and sample standard deviation (n - 1), as the paper's Table 1 gives them.
std::pair<double, double> mean_std(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) {
    sum += x;
  }
  const double mean = sum / double(v.size());
  double ss = 0.0;
  for (const double x : v) {
    ss += (x - mean) * (x - mean);
  }
  return {mean, v.size() > 1 ? std::sqrt(ss / double(v.size() - 1)) : 0.0};
}

void print_method(const char* name, const nlohmann::ordered_json& j) {
  std::cout << "  " << std::left << std::setw(10) << name << std::right << std::fixed
            << std::setprecision(2) << std::setw(7) << 100.0 * j["accuracy"].get<double>() << "%  "
            << std::setprecision(3) << std::setw(8) << j["ms_per_image"].get<double>() << " ms";
  if (j.contains("match_ms_per_image")) {
    std::cout << std::setw(9) << j["match_ms_per_image"].get<double>() << " ms";
  } else {
    std::cout << "             ";
  }
  if (j.contains("yaw_error_deg_median")) {
    std::cout << std::setprecision(1) << std::setw(8) << j["yaw_error_deg_median"].get<double>()
              << " deg";
  }
  std::cout << '\n';
}

// --stage sift (SIFT over every class) and full (also the two stages together), beside the
// pre-stage alone.
int run_eval_sift_stages(const EvalArgs& a, const CoilDataset& data) {
  cv::setNumThreads(1);  // --tilts and --mask use OpenCV; its workers are not lfr's to time
  CoilSiftSettings settings;
  settings.step = a.config == "every35" ? 35 : 90;
  settings.candidates = a.candidates;
  settings.upsample_query = a.upsample_query;
  settings.ratio = a.ratio;
  settings.vote_margin = a.vote_margin;
  settings.database_out = a.database_out;
  settings.budget = a.budget;
  settings.max_octaves = a.max_octaves;
  settings.mask = a.mask;
  settings.tilts = a.tilts;
  ProgressBar bar("lfr eval coil: matching", "images");
  const auto result = evaluate_coil_sift(
      data, settings, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  bar.finish();
  if (!result) {
    std::cerr << "lfr eval coil: " << result.error() << '\n';
    return 1;
  }
  const auto& out = *result;
  if (a.stage == "sift") {
    auto trimmed = out;
    trimmed.erase("two_stage");
    if (a.json) {
      std::cout << trimmed.dump() << '\n';
      return 0;
    }
  } else if (a.json) {
    std::cout << out.dump() << '\n';
    return 0;
  }
  std::cout << "main stage, " << out["config"].get<std::string>() << ", heldout, "
            << data.objects.size() << " objects, " << out["database_entries"].get<std::size_t>()
            << " database descriptors\n"
            << "  method     top-1     per image     match  yaw error (median)\n";
  print_method("prestage", out["prestage"]);
  print_method("sift_all", out["sift_all"]);
  if (a.stage == "full") {
    print_method("two_stage", out["two_stage"]);
    const double gain =
        out["two_stage"]["accuracy"].get<double>() - out["prestage"]["accuracy"].get<double>();
    std::cout << "two stages vs the pre-stage alone: " << std::showpos << std::setprecision(2)
              << 100.0 * gain << std::noshowpos << " points; trimmed matching "
              << std::setprecision(1)
              << out["sift_all"]["match_ms_per_image"].get<double>() /
                     out["two_stage"]["match_ms_per_image"].get<double>()
              << "x faster than untrimmed (" << a.candidates << " candidate classes)\n";
  }
  return 0;
}

// The rows to evaluate: Table 1's, or the one tree of a sparse configuration.
std::vector<ForestConfig> row_configs(const EvalArgs& a) {
  if (a.config == "table1") {
    return table1_configs();
  }
  return {every_config(a.config == "every35" ? 35 : 90)};
}

// What the summary needs from the rows, gathered as each row is evaluated.
struct RowTotals {
  // Top-k recall over the rows: the mean of the rows' recalls (rows with nothing to test left
  // out); for a single-row configuration, that row's.
  double topk_sum[4] = {};
  std::size_t topk_rows = 0;
  std::vector<double> yaw_errors;
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json readings = nlohmann::json::array();
  std::vector<double> single;             // single trees' accuracies
  std::vector<double> forests;            // forests' accuracies
  std::vector<double> paper_differences;  // |accuracy - Table 1's| of the rows that have both
  std::vector<double> classify_ms;
};

// A row's JSON: null figures where it had nothing to test.
nlohmann::json row_json(const ForestConfig& c, const RowResult& r, bool improved) {
  nlohmann::json row = {{"trees", c.trees.size()},
                        {"angles", angles_text(c.trees)},
                        {"label", c.label},
                        {"tested", r.tested}};
  row["accuracy"] = r.tested > 0 ? nlohmann::json(r.accuracy) : nullptr;
  if (improved) {
    nlohmann::json topk;
    for (std::size_t k = 0; k < 4; ++k) {
      topk[std::to_string(kTopK[k])] = r.tested > 0 ? nlohmann::json(r.topk[k]) : nullptr;
    }
    row["topk"] = topk;
    row["yaw_error_deg_median"] =
        r.yaw_error_deg.empty() ? nlohmann::json(nullptr) : nlohmann::json(median(r.yaw_error_deg));
  } else {
    row["nearest_centre_accuracy"] =
        r.tested > 0 ? nlohmann::json(r.nearest_centre_accuracy) : nullptr;
  }
  row["paper_accuracy"] = c.paper_accuracy >= 0.0 ? nlohmann::json(c.paper_accuracy) : nullptr;
  if (!c.reading.empty()) {
    row["reading"] = c.reading;
  }
  return row;
}

void add_row(RowTotals& totals, const ForestConfig& c, const RowResult& r, bool improved) {
  totals.classify_ms.insert(totals.classify_ms.end(), r.classify_ms.begin(), r.classify_ms.end());
  // A row whose trees saw every view has nothing to test under heldout: no figure, and
  // it stays out of the averages.
  if (r.tested > 0) {
    (c.trees.size() == 1 ? totals.single : totals.forests).push_back(r.accuracy);
    if (c.paper_accuracy >= 0.0) {
      totals.paper_differences.push_back(std::abs(r.accuracy - c.paper_accuracy));
    }
  }
  if (improved) {
    if (r.tested > 0) {
      for (std::size_t k = 0; k < 4; ++k) {
        totals.topk_sum[k] += r.topk[k];
      }
      ++totals.topk_rows;
    }
    totals.yaw_errors.insert(totals.yaw_errors.end(), r.yaw_error_deg.begin(),
                             r.yaw_error_deg.end());
  }
  if (!c.reading.empty()) {
    totals.readings.push_back(c.label + ": " + c.reading);
  }
  totals.rows.push_back(row_json(c, r, improved));
}

void print_prestage_header(const EvalArgs& a, const CoilDataset& data, bool improved) {
  std::cout << "pre-stage, method " << a.method;
  if (!improved) {
    std::cout << " (feature " << recog::name(a.feature) << ", split " << recog::name(a.split)
              << ", leaves of at most " << a.leaf_classes << " classes)";
  }
  std::cout << ", protocol " << a.protocol << ", " << data.objects.size() << " objects, "
            << data.images.size() << " images\n"
            << (improved ? "trees  top-1     top-10   paper   training angles\n"
                         : "trees  accuracy  nearest  paper   training angles\n"
                           "(nearest: the class of the nearest centre over all leaves, "
                           "which the tree's O(log N) descent approximates)\n");
}

// A row of the table, printed as soon as the row is evaluated, before the next is trained.
void print_row(const ForestConfig& c, const RowResult& r, bool improved) {
  std::cout << std::setw(5) << c.trees.size() << "  " << std::fixed << std::setprecision(2);
  if (r.tested > 0) {
    std::cout << std::setw(7) << 100.0 * r.accuracy << "%  " << std::setw(7)
              << 100.0 * (improved ? r.topk[3] : r.nearest_centre_accuracy) << "%  ";
  } else {
    std::cout << "  (none)   (none)  ";
  }
  if (c.paper_accuracy >= 0.0) {
    std::cout << std::setw(5) << 100.0 * c.paper_accuracy << "%";
  } else {
    std::cout << "     -";
  }
  std::cout << "  " << c.label << '\n';
}

// The JSON of `lfr eval coil --stage prestage`: the rows, their averages (null where no row
// of the kind had anything to test) and the time per image.
nlohmann::json prestage_summary(const EvalArgs& a, const CoilDataset& data, const RowTotals& totals,
                                bool improved) {
  const double ms_feature = improved ? data.ms_histogram_median : data.ms_feature_median;
  const double ms_classify = median(totals.classify_ms);
  nlohmann::json out = {{"method", a.method},
                        {"stage", a.stage},
                        {"protocol", a.protocol},
                        {"config", a.config},
                        {"objects", data.objects.size()},
                        {"images", data.images.size()},
                        {"rows", totals.rows},
                        {"readings", totals.readings},
                        {"ms_feature_median", ms_feature},
                        {"ms_classify_median", ms_classify},
                        {"ms_per_image", ms_feature + ms_classify}};
  if (improved) {
    nlohmann::json topk_all;
    for (std::size_t k = 0; k < 4; ++k) {
      topk_all[std::to_string(kTopK[k])] =
          totals.topk_rows > 0 ? nlohmann::json(totals.topk_sum[k] / double(totals.topk_rows))
                               : nullptr;
    }
    out["topk"] = topk_all;
    out["topk_rows"] = totals.topk_rows;
    out["yaw_error_deg_median"] = totals.yaw_errors.empty()
                                      ? nlohmann::json(nullptr)
                                      : nlohmann::json(median(totals.yaw_errors));
  }
  if (!improved) {
    out["feature"] = recog::name(a.feature);
    out["tree_split"] = recog::name(a.split);
    out["object_threshold"] = a.object_threshold;
    out["leaf_classes"] = a.leaf_classes;
  }
  // How far the rows are from Table 1's (the paper method's target): the mean absolute
  // difference, in accuracy (0..1), over the rows that have both figures.
  double difference = 0.0;
  for (const double d : totals.paper_differences) {
    difference += d;
  }
  out["paper_mean_abs_difference"] =
      totals.paper_differences.empty()
          ? nlohmann::json(nullptr)
          : nlohmann::json(difference / double(totals.paper_differences.size()));
  out["single_tree_avg"] = nullptr;
  out["single_tree_std"] = nullptr;
  out["forest_avg"] = nullptr;
  out["forest_std"] = nullptr;
  if (!totals.single.empty()) {
    const auto [m, s] = mean_std(totals.single);
    out["single_tree_avg"] = m;
    out["single_tree_std"] = s;
  }
  if (!totals.forests.empty()) {
    const auto [m, s] = mean_std(totals.forests);
    out["forest_avg"] = m;
    out["forest_std"] = s;
  }
  return out;
}

// The text under the table, from the summary's figures; the stream is still fixed with two
// decimals from the rows.
void print_prestage_summary(const EvalArgs& a, const nlohmann::json& out, const RowTotals& totals,
                            bool improved) {
  if (!totals.single.empty()) {
    std::cout << "single trees: " << 100.0 * out["single_tree_avg"].get<double>() << "% +- "
              << 100.0 * out["single_tree_std"].get<double>() << "%"
              << (a.config == "table1" ? "  (paper: 65.67% +- 3.44%)" : "") << '\n';
  }
  if (!totals.forests.empty()) {
    std::cout << "forests:      " << 100.0 * out["forest_avg"].get<double>() << "% +- "
              << 100.0 * out["forest_std"].get<double>() << "%  (paper: 74.72% +- 3.38%)\n";
  }
  if (improved && totals.topk_rows > 0) {
    std::cout << (totals.topk_rows == 1 ? "top-k recall:" : "top-k recall, mean over the rows:");
    for (const std::size_t k : kTopK) {
      std::cout << "  top-" << k << " " << 100.0 * out["topk"][std::to_string(k)].get<double>()
                << "%";
    }
    std::cout << '\n';
  }
  if (improved && !totals.yaw_errors.empty()) {
    std::cout << "yaw of the best view, where the class is right: median error "
              << median(totals.yaw_errors) << " degrees\n";
  }
  if (!out["paper_mean_abs_difference"].is_null()) {
    std::cout << "rows against Table 1: mean absolute difference "
              << 100.0 * out["paper_mean_abs_difference"].get<double>() << " points over "
              << totals.paper_differences.size() << " rows\n";
  }
  for (const auto& r : totals.readings) {
    std::cout << "reading: " << r.get<std::string>() << '\n';
  }
  std::cout << "time per image: " << std::setprecision(4) << out["ms_per_image"].get<double>()
            << " ms (features " << out["ms_feature_median"].get<double>() << " ms, classification "
            << out["ms_classify_median"].get<double>() << " ms; medians)\n";
}

// --stage prestage: the rows of the configuration, one table row each as it is evaluated
// (text), then the averages and the time per image.
int run_eval_prestage(const EvalArgs& a, const CoilDataset& data) {
  const bool heldout = a.protocol == "heldout";
  const bool improved = a.method == "improved";
  if (!a.json) {
    print_prestage_header(a, data, improved);
  }
  RowTotals totals;
  for (const auto& c : row_configs(a)) {
    const RowResult r =
        improved ? evaluate_improved(data, c, heldout) : evaluate_paper(data, c, heldout, a);
    add_row(totals, c, r, improved);
    if (!a.json) {
      print_row(c, r, improved);
    }
  }
  const nlohmann::json out = prestage_summary(a, data, totals, improved);
  if (a.json) {
    std::cout << out.dump() << '\n';
    return 0;
  }
  print_prestage_summary(a, out, totals, improved);
  return 0;
}

int run_eval(const EvalArgs& a) {
  const bool sift_stage = a.stage != "prestage";
  if (sift_stage && (a.config == "table1" || a.protocol != "heldout")) {
    std::cerr << "lfr eval coil: --stage " << a.stage
              << " needs --config every35 or every90 and --protocol heldout\n";
    return 2;
  }
  ProgressBar bar("lfr eval coil: loading", "images");
  CoilLoadOptions load;
  load.grey = sift_stage;  // only SIFT needs the grey copies
  load.max_objects = a.objects;
  load.object_threshold = a.object_threshold;
  const auto data = load_coil(
      a.dir, [&](std::size_t done, std::size_t total) { bar.update(done, total); }, load);
  bar.finish();
  if (!data) {
    std::cerr << "lfr eval coil: " << data.error() << '\n';
    return 1;
  }
  return sift_stage ? run_eval_sift_stages(a, *data) : run_eval_prestage(a, *data);
}

}  // namespace

Command add_eval_coil_command(CLI::App& eval) {
  auto* coil = eval.add_subcommand(
      "coil", "Pre-stage classification on a COIL-100 folder (objN__A.png): the paper's Table 1");
  auto args = std::make_shared<EvalArgs>();
  coil->add_option("--dir", args->dir, "Folder of objN__A.png images")->required();
  coil->add_option("--stage", args->stage,
                   "The pre-stage; SIFT over every class (sift); or also the two stages "
                   "together, SIFT trimmed to the pre-stage's candidates (full)")
      ->check(CLI::IsMember({"prestage", "sift", "full"}))
      ->capture_default_str();
  add_enum_option(*coil, "--feature", args->feature,
                  "--method paper: the mean colour over the whole reduced image or over its "
                  "object's pixels");
  add_enum_option(*coil, "--tree-split", args->split,
                  "--method paper: how a tree halves its class sets, top-down along their "
                  "principal axis or bottom-up by pairing the nearest");
  coil->add_option("--object-threshold", args->object_threshold,
                   "--feature object_mean: a reduced image's pixel is the object's where its "
                   "brightest channel exceeds this (0..255; COIL-100's background is black)")
      ->check(CLI::Range(0.0f, 254.0f))
      ->capture_default_str();
  coil->add_option("--leaf-classes", args->leaf_classes,
                   "--method paper: how many classes a tree's leaf may hold (the descent stops "
                   "at the first node with at most this many below it and takes the nearest "
                   "of their centres; 1: a complete tree)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{100}))
      ->capture_default_str();
  coil->add_option("--candidates", args->candidates,
                   "--stage full: the pre-stage's candidate classes that SIFT searches")
      ->check(CLI::Range(std::size_t{1}, recog::kMaxFallbackCandidates))
      ->capture_default_str();
  coil->add_option("--objects", args->objects, "Only the first N objects (0: all)")
      ->capture_default_str();
  coil->add_option("--ratio", args->ratio,
                   "--stage sift|full: Lowe's ratio test (second neighbour from another class)")
      ->check(CLI::Range(0.1f, 1.0f))
      ->capture_default_str();
  coil->add_option("--budget", args->budget,
                   "--stage sift|full: keep only the query's N strongest keypoints (0: all)")
      ->capture_default_str();
  coil->add_option("--max-octaves", args->max_octaves,
                   "--stage sift|full: the query's SIFT octaves (0: as many as fit)")
      ->check(CLI::Range(0, 16))
      ->capture_default_str();
  coil->add_flag("--mask", args->mask,
                 "--stage sift|full: the query's keypoints only on the object (its black "
                 "background thresholded, as a depth camera's segmentation would give)");
  coil->add_option("--tilts", args->tilts,
                   "--stage sift|full: also train on each view squeezed horizontally by these "
                   "factors (affine SIFT's simulated views; e.g. 0.87,0.71 for 30 and 45 "
                   "degrees of turn)")
      ->delimiter(',')
      ->check(CLI::Range(0.3f, 1.0f));
  coil->add_option("--database-out", args->database_out,
                   "--stage sift|full: save the training views' SIFT database (.lfm)");
  coil->add_option("--vote-margin", args->vote_margin,
                   "--stage full, nothing verified: ratio-test matches a candidate needs over "
                   "the pre-stage's first to replace it")
      ->capture_default_str();
  coil->add_flag("--upsample-query", args->upsample_query,
                 "--stage sift|full: the query's SIFT with the upsampled octave (training "
                 "views always have it)");
  coil->add_option("--method", args->method,
                   "The paper's decision trees and forests, or the improved pre-stage (colour "
                   "histograms, top-k candidates with a coarse yaw)")
      ->check(CLI::IsMember({"paper", "improved"}))
      ->capture_default_str();
  coil->add_option("--config", args->config,
                   "Training angles: the 12 rows of Table 1, or one tree on views every 35 or "
                   "90 degrees")
      ->check(CLI::IsMember({"table1", "every35", "every90"}))
      ->capture_default_str();
  coil->add_option("--protocol", args->protocol,
                   "Test on all 72 views of each object (paper) or only on views no tree was "
                   "trained on (heldout)")
      ->check(CLI::IsMember({"paper", "heldout"}))
      ->capture_default_str();
  coil->add_flag("--json", args->json, "Print one JSON object");
  return {coil, [args] { return run_eval(*args); }};
}

}  // namespace lfr::tools
