#pragma once
// What `lfr pose` and `lfr eval pose` share: an object database, the light fields it was
// trained from (matched by identity, never by path: a light field the database does not
// know, or a database object without its light field, is refused with a clear error), one
// renderer per object on the backend asked for, and the recogniser over them.

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lfr/platform/clock.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/pose/recogniser.hpp"
#include "lfr/recog/pose/view_synthesiser.hpp"
#include "render_backend.hpp"

namespace lfr::tools {

// A ViewSynthesiser over a RenderBackend (CPU or GLES, after any fallback).
class BackendSynthesiser final : public recog::ViewSynthesiser {
 public:
  // Renders its candidates in `mode` (the recogniser's RecogniserConfig::render_mode, as
  // recog::Onboard's synthesisers do).
  BackendSynthesiser(OpenedLightField opened, std::size_t max_batch, lf::RenderMode mode)
      : opened_(std::move(opened)), max_batch_(max_batch), mode_(mode) {}
  [[nodiscard]] const lf::LightFieldInfo& info() const noexcept override {
    return opened_.file->info();
  }
  [[nodiscard]] std::size_t max_batch() const noexcept override { return max_batch_; }
  expected<void, recog::Error> compare(const lf::Intrinsics& k, std::span<const lf::Pose> poses,
                                       const lf::ObservedImage& observed,
                                       std::span<lf::Dissimilarity> out) noexcept override;
  expected<void, recog::Error> render(const lf::Intrinsics& k, const lf::Pose& pose,
                                      const lf::ViewBuffers& out) noexcept override;
  [[nodiscard]] RenderBackend& backend() noexcept { return opened_.renderer; }

 private:
  OpenedLightField opened_;
  std::size_t max_batch_;
  lf::RenderMode mode_;
};

struct LoadedRecogniser {
  std::unique_ptr<recog::ObjectDatabase> database;  // held in place: the recogniser keeps it
  std::vector<std::unique_ptr<BackendSynthesiser>> synthesisers;  // in database order
  std::unique_ptr<recog::Recogniser> recogniser;
  [[nodiscard]] std::string backend_name() const;
};

// Errors come back as "<who>: ..." lines for std::cerr.
expected<LoadedRecogniser, std::string> load_recogniser(
    const std::string& database_path, const std::vector<std::string>& light_fields, Backend backend,
    const recog::RecogniserConfig& config, const Clock& clock, std::string_view who);
// The same over a database already in memory.
expected<LoadedRecogniser, std::string> load_recogniser(
    recog::ObjectDatabase database, const std::vector<std::string>& light_fields, Backend backend,
    const recog::RecogniserConfig& config, const Clock& clock, std::string_view who);

// The estimate drawn over its RGB8 frame (k's size), for a person to check: the object
// rendered at the estimated pose blended in, its axes and bounding sphere's outline on top.
// A recognition's milliseconds per stage, by name (as `lfr pose` prints them).
nlohmann::ordered_json stages_json(const recog::RecognitionTimes& ms);

void draw_recognition(std::span<std::uint8_t> rgb, const lf::Intrinsics& k,
                      const recog::Recognition& r, LoadedRecogniser& loaded);

}  // namespace lfr::tools
