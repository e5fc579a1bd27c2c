#pragma once
// The improved pre-stage: hands the main stage a short list of candidate classes that
// almost surely holds the right one, each with a score and a coarse yaw. Every training view
// keeps its colour histogram (ColourHistogram); an image's score for a class is the best
// Bhattacharyya coefficient between its histogram and the class's views, and the yaw is
// that view's. The training histograms are stored bin-major, so a query touches only the
// rows of its own non-empty bins, each a contiguous run over all views (it vectorises).
// Buffers are sized at train(); classify() allocates nothing. One caller at a time (it
// uses the model's scratch).

#include <cstdint>
#include <span>
#include <vector>

#include "lfr/platform/expected.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/prestage/colour_histogram.hpp"

namespace lfr::recog {

struct Candidate {
  std::uint16_t class_id = 0;
  std::uint16_t yaw = 0;  // degrees: the best-matching training view's
  float score = 0.0f;     // Bhattacharyya coefficient, 0 .. 1
};

struct TrainingView {
  ColourHistogram histogram;
  std::uint16_t class_id = 0;
  std::uint16_t yaw = 0;
};

class HistogramPrestage {
 public:
  static expected<HistogramPrestage, Error> train(std::span<const TrainingView> views);

  // The best min(out.size(), classes()) candidates, best first; returns how many.
  std::size_t classify(const ColourHistogram& image, std::span<Candidate> out) noexcept;

  [[nodiscard]] std::size_t classes() const noexcept { return class_ids_.size(); }
  [[nodiscard]] std::size_t views() const noexcept { return view_class_.size(); }

 private:
  std::vector<float> bins_;                // bins_[bin * views + view]
  std::vector<std::uint16_t> view_class_;  // index into class_ids_
  std::vector<std::uint16_t> view_yaw_;
  std::vector<std::uint16_t> class_ids_;  // ascending
  // Scratch for classify().
  std::vector<float> view_score_;
  std::vector<float> class_score_;
  std::vector<std::uint32_t> class_view_;
};

}  // namespace lfr::recog
