#pragma once
// What an onboard vehicle module links: from a configuration (onboard_config.hpp) to a
// running recognition pipeline. create() loads the object database and the light fields it
// was trained from (matched by identity, never by file name), prepares each light field once
// and gives every worker its own CPU renderer over it, its own copy of the database, its own
// recogniser, and the pipeline over them; then
//
//   auto onboard = Onboard::create(config, clock);   // init: loads, sizes, allocates
//   onboard->pipeline().start();
//   ... pipeline().submit(frame) per synchronised frame; results to the callback or poll()
//   onboard->pipeline().stop();                      // every frame accounted for
//
// Errors from create() are one line for a person ("objects.lfm: ...").

#include <memory>
#include <string>
#include <vector>

#include "lfr/lf/render/cpu_renderer.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/onboard/onboard_config.hpp"
#include "lfr/recog/pipeline/pipeline.hpp"
#include "lfr/recog/pose/recogniser.hpp"
#include "lfr/recog/pose/view_synthesiser.hpp"

namespace lfr::recog {

class Onboard {
 public:
  // The clock must outlive it.
  static expected<std::unique_ptr<Onboard>, std::string> create(const OnboardConfig& config,
                                                                const Clock& clock);
  ~Onboard();
  Onboard(const Onboard&) = delete;
  Onboard& operator=(const Onboard&) = delete;

  [[nodiscard]] Pipeline& pipeline() noexcept { return *pipeline_; }
  [[nodiscard]] const ObjectDatabase& database() const noexcept { return *databases_.front(); }
  [[nodiscard]] const OnboardConfig& config() const noexcept { return config_; }
  // Object `class_id`'s light field (database order), for drawing what was recognised.
  [[nodiscard]] const lf::LightFieldFile& light_field(std::size_t class_id) const noexcept {
    return files_[class_id];
  }

 private:
  Onboard() = default;

  OnboardConfig config_;
  // One per worker: matching uses the database's own scratch, so each recogniser has its own
  // copy (a few MB; the light fields, the large part, are shared).
  std::vector<std::unique_ptr<ObjectDatabase>> databases_;
  std::vector<lf::LightFieldFile> files_;   // database order
  std::vector<lf::CpuRenderer> renderers_;  // worker-major: workers x objects
  std::vector<std::unique_ptr<CpuSynthesiser>> synthesisers_;
  std::vector<std::unique_ptr<Recogniser>> recognisers_;
  std::vector<std::unique_ptr<RecogniserProcessor>> processors_;
  std::unique_ptr<Pipeline> pipeline_;
};

}  // namespace lfr::recog
