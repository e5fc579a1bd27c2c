#include "lfr/recog/onboard/onboard.hpp"

#include <cstdio>

#include "lfr/lf/error.hpp"
#include "lfr/lf/render/prepared_light_field.hpp"

namespace lfr::recog {
namespace {

std::string hex(std::uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08x", v);
  return s;
}

}  // namespace

Onboard::~Onboard() = default;

expected<std::unique_ptr<Onboard>, std::string> Onboard::create(const OnboardConfig& config,
                                                                const Clock& clock) {
  std::unique_ptr<Onboard> o(new Onboard());
  o->config_ = config;
  auto db = load_object_database(config.database);
  if (!db) {
    return unexpected(config.database + ": " + std::string(message(db.error())));
  }
  o->databases_.push_back(std::make_unique<ObjectDatabase>(std::move(*db)));
  for (std::size_t w = 1; w < config.pipeline.workers; ++w) {
    o->databases_.push_back(std::make_unique<ObjectDatabase>(*o->databases_.front()));
  }
  const auto objects = o->databases_.front()->objects();
  std::vector<std::optional<lf::LightFieldFile>> files(objects.size());
  for (const std::string& path : config.light_fields) {
    auto file = lf::LightFieldFile::open(path);
    if (!file) {
      return unexpected(path + ": " + std::string(lf::message(file.error())));
    }
    std::size_t c = 0;
    while (c < objects.size() && objects[c].light_field_id != file->identity()) {
      ++c;
    }
    if (c == objects.size()) {
      return unexpected(path + ": light field " + hex(file->identity()) +
                        " is not one the database was trained from");
    }
    files[c] = std::move(*file);
  }
  for (std::size_t c = 0; c < objects.size(); ++c) {
    if (!files[c]) {
      return unexpected(config.database + ": object '" + objects[c].name +
                        "' was trained from light field " + hex(objects[c].light_field_id) +
                        ", and no light field given is it");
    }
    o->files_.push_back(std::move(*files[c]));
  }
  // Each light field prepared once; every worker renders it through its own renderer (a
  // renderer serves one frame at a time), so the workers never wait for each other.
  // The warp's tables and scratch only where the recogniser renders that way. Block-coded
  // maps stay in their blocks where the configuration asks (the warp too: it decodes the
  // depth it warps as it renders).
  lf::RenderSettings settings;
  settings.warp = config.recogniser.render_mode == lf::RenderMode::warp;
  const lf::PreparedMaps maps = config.in_blocks ? lf::CpuRenderer::maps_needed(settings)
                                                 : lf::PreparedMaps::colour_and_depth;
  std::vector<std::shared_ptr<const lf::PreparedLightField>> prepared;
  for (const lf::LightFieldFile& f : o->files_) {
    auto p = lf::PreparedLightField::create(f, settings, maps);
    if (!p) {
      return unexpected("cannot prepare light field " + hex(f.identity()) + ": " +
                        std::string(lf::message(p.error())));
    }
    prepared.push_back(std::move(*p));
  }
  const std::size_t workers = config.pipeline.workers;
  o->renderers_.reserve(workers * objects.size());
  const std::size_t pixels = config.camera.pixels();
  std::vector<FrameProcessor*> processors;
  for (std::size_t w = 0; w < workers; ++w) {
    std::vector<ViewSynthesiser*> synths;
    for (std::size_t c = 0; c < objects.size(); ++c) {
      auto r = lf::CpuRenderer::create(prepared[c]);
      if (!r) {
        return unexpected("cannot create a renderer: " + std::string(lf::message(r.error())));
      }
      o->renderers_.push_back(std::move(*r));
      auto s = CpuSynthesiser::create(o->renderers_.back(), pixels, config.recogniser.render_mode);
      if (!s) {
        return unexpected("cannot create a synthesiser: " + std::string(message(s.error())));
      }
      o->synthesisers_.push_back(std::make_unique<CpuSynthesiser>(std::move(*s)));
      synths.push_back(o->synthesisers_.back().get());
    }
    auto rec = Recogniser::create(config.recogniser, *o->databases_[w], synths, clock);
    if (!rec) {
      return unexpected("recogniser: " + std::string(message(rec.error())));
    }
    o->recognisers_.push_back(std::make_unique<Recogniser>(std::move(*rec)));
    o->processors_.push_back(std::make_unique<RecogniserProcessor>(*o->recognisers_.back()));
    processors.push_back(o->processors_.back().get());
  }
  auto pipeline = Pipeline::create(config.pipeline, processors, clock);
  if (!pipeline) {
    return unexpected("pipeline: " + std::string(message(pipeline.error())));
  }
  o->pipeline_ = std::move(*pipeline);
  return o;
}

}  // namespace lfr::recog
