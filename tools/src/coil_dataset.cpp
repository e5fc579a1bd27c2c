#include "coil_dataset.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "lfr/recog/prestage/colour_feature.hpp"
#include "lfr/recog/sift/octave_pyramid.hpp"
#include "median.hpp"

namespace lfr::tools {
namespace {

// 128 -> 64 -> 32 -> 16: the paper does not say how far it reduces; the mean barely depends
// on it (the binomial filter keeps the mean), 16 x 16 is where a small image is still an image.
constexpr int kLevels = 4;

// "objN__A.png" -> (N, A); anything else is not a COIL image. Digits only, at most 5 and 3.
bool parse_name(const std::string& name, int& object, int& angle) {
  const auto digits = [&](std::size_t& at, std::size_t max, int& value) {
    const std::size_t start = at;
    value = 0;
    while (at < name.size() && at - start < max && name[at] >= '0' && name[at] <= '9') {
      value = value * 10 + (name[at] - '0');
      ++at;
    }
    return at > start;
  };
  if (name.rfind("obj", 0) != 0) {
    return false;
  }
  std::size_t at = 3;
  if (!digits(at, 5, object) || name.compare(at, 2, "__") != 0) {
    return false;
  }
  at += 2;
  return digits(at, 3, angle) && name.compare(at, std::string::npos, ".png") == 0;
}

struct Entry {
  std::uint16_t object = 0;
  std::uint16_t angle = 0;
  std::string path;
};

}  // namespace

expected<CoilDataset, std::string> load_coil(
    const std::string& dir, const std::function<void(std::size_t, std::size_t)>& progress,
    const CoilLoadOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    return unexpected("not a folder: " + dir);
  }
  std::vector<Entry> entries;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string file = e.path().filename().string();
    int object = 0;
    int angle = 0;
    if (!parse_name(file, object, angle)) {
      continue;
    }
    if (object < 1 || object > 65534 || angle % 5 != 0 || angle > 355) {
      return unexpected("unexpected object number or angle in " + file);
    }
    entries.push_back(
        {static_cast<std::uint16_t>(object), static_cast<std::uint16_t>(angle), e.path().string()});
  }
  if (ec) {
    return unexpected("cannot read " + dir + ": " + ec.message());
  }
  if (entries.empty()) {
    return unexpected("no objN__A.png images in " + dir);
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.object < b.object || (a.object == b.object && a.angle < b.angle);
  });
  if (options.max_objects > 0) {
    std::size_t objects = 0;
    std::size_t keep = 0;
    for (; keep < entries.size(); ++keep) {
      if (keep == 0 || entries[keep].object != entries[keep - 1].object) {
        if (++objects > options.max_objects) {
          break;
        }
      }
    }
    entries.resize(keep);
  }
  CoilDataset out;
  std::vector<double> ms;
  std::vector<double> ms_histogram;
  std::optional<recog::OctavePyramid> pyramid;
  cv::Size size;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const cv::Mat bgr = cv::imread(entries[i].path, cv::IMREAD_COLOR);
    if (bgr.empty()) {
      return unexpected("cannot read image " + entries[i].path);
    }
    if (!pyramid) {
      size = bgr.size();
      auto p = recog::OctavePyramid::create(static_cast<std::uint32_t>(size.width),
                                            static_cast<std::uint32_t>(size.height), kLevels, 3);
      if (!p) {
        return unexpected("unsupported image size in " + entries[i].path);
      }
      pyramid = std::move(*p);
    } else if (bgr.size() != size) {
      return unexpected("image size differs from the first image's: " + entries[i].path);
    }
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    const auto t0 = std::chrono::steady_clock::now();
    const auto built = pyramid->build_rgb8(rgb.data, static_cast<std::uint32_t>(rgb.cols),
                                           static_cast<std::uint32_t>(rgb.rows), rgb.step[0]);
    if (!built) {
      return unexpected("cannot reduce " + entries[i].path);
    }
    const recog::PyramidLevel reduced = pyramid->level(pyramid->levels() - 1);
    const glm::vec3 f = recog::mean_rgb(reduced);
    const glm::vec3 object_f = recog::object_mean_rgb(reduced, options.object_threshold);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const auto t1 = std::chrono::steady_clock::now();
    auto histogram =
        recog::ColourHistogram::compute(rgb.data, static_cast<std::uint32_t>(rgb.cols),
                                        static_cast<std::uint32_t>(rgb.rows), rgb.step[0]);
    ms_histogram.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count());
    if (!histogram) {
      return unexpected("cannot take the histogram of " + entries[i].path);
    }
    out.images.push_back({entries[i].object, entries[i].angle, f, object_f, *histogram, {}});
    if (options.grey) {
      cv::Mat grey;
      cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
      out.images.back().grey.assign(grey.datastart, grey.dataend);
    }
    if (out.objects.empty() || out.objects.back() != entries[i].object) {
      out.objects.push_back(entries[i].object);
    }
    if (progress) {
      progress(i + 1, entries.size());
    }
  }
  out.width = static_cast<std::uint32_t>(size.width);
  out.height = static_cast<std::uint32_t>(size.height);
  out.ms_feature_median = median(ms);
  out.ms_histogram_median = median(ms_histogram);
  return out;
}

}  // namespace lfr::tools
