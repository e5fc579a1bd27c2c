#include "recogniser_setup.hpp"

#include "contact_sheet.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/platform/panic.hpp"

#include <iomanip>
#include <iostream>
#include <sstream>

namespace lfr::tools {
namespace {

constexpr std::size_t kBatch = 16;

std::string hex(std::uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << std::setw(8) << std::setfill('0') << v;
  return s.str();
}

}  // namespace

expected<void, recog::Error> BackendSynthesiser::compare(
    const lf::Intrinsics& k, std::span<const lf::Pose> poses, const lf::ObservedImage& observed,
    std::span<lf::Dissimilarity> out) noexcept {
  if (poses.size() > max_batch_) {
    return unexpected(recog::Error::capacity_exceeded);
  }
  if (!opened_.renderer.render_and_compare(k, poses, mode_, observed, out)) {
    return unexpected(recog::Error::invalid_input);
  }
  return {};
}

expected<void, recog::Error> BackendSynthesiser::render(const lf::Intrinsics& k,
                                                        const lf::Pose& pose,
                                                        const lf::ViewBuffers& out) noexcept {
  if (!opened_.renderer.render(k, pose, mode_, out)) {
    return unexpected(recog::Error::invalid_input);
  }
  return {};
}

std::string LoadedRecogniser::backend_name() const {
  return synthesisers.empty() ? "cpu" : std::string(synthesisers.front()->backend().name());
}

expected<LoadedRecogniser, std::string> load_recogniser(
    const std::string& database_path, const std::vector<std::string>& light_fields, Backend backend,
    const recog::RecogniserConfig& config, const Clock& clock, std::string_view who) {
  auto db = recog::load_object_database(database_path);
  if (!db) {
    return unexpected(std::string(who) + ": " + database_path + ": " +
                      std::string(recog::message(db.error())));
  }
  return load_recogniser(std::move(*db), light_fields, backend, config, clock, who);
}

expected<LoadedRecogniser, std::string> load_recogniser(
    recog::ObjectDatabase database, const std::vector<std::string>& light_fields, Backend backend,
    const recog::RecogniserConfig& config, const Clock& clock, std::string_view who) {
  LoadedRecogniser out{std::make_unique<recog::ObjectDatabase>(std::move(database)), {}, {}};
  const auto objects = out.database->objects();
  out.synthesisers.resize(objects.size());
  lf::RenderSettings settings;
  settings.threads = 2;
  settings.warp = config.render_mode == lf::RenderMode::warp;
  lf::GlesRendererOptions capacity;
  capacity.max_width = 256;
  capacity.max_height = 256;
  capacity.max_batch = kBatch;
  capacity.modes = lf::mode_bit(config.render_mode);
  for (const std::string& path : light_fields) {
    auto opened = open_light_field(path, backend, settings, capacity, who);
    if (!opened) {
      return unexpected(std::string(who) + ": cannot use " + path);
    }
    const std::uint32_t id = opened->file->identity();
    std::size_t c = 0;
    while (c < objects.size() && objects[c].light_field_id != id) {
      ++c;
    }
    if (c == objects.size()) {
      return unexpected(std::string(who) + ": " + path + " (light field " + hex(id) +
                        ") is not one the database was trained from");
    }
    out.synthesisers[c] =
        std::make_unique<BackendSynthesiser>(std::move(*opened), kBatch, config.render_mode);
  }
  std::vector<recog::ViewSynthesiser*> synths;
  for (std::size_t c = 0; c < objects.size(); ++c) {
    if (!out.synthesisers[c]) {
      return unexpected(std::string(who) + ": the database's object '" + objects[c].name +
                        "' was trained from light field " + hex(objects[c].light_field_id) +
                        ", and no --lf given is it");
    }
    synths.push_back(out.synthesisers[c].get());
  }
  auto recogniser = recog::Recogniser::create(config, *out.database, synths, clock);
  if (!recogniser) {
    return unexpected(std::string(who) + ": cannot set up the recogniser: " +
                      std::string(recog::message(recogniser.error())));
  }
  out.recogniser = std::make_unique<recog::Recogniser>(std::move(*recogniser));
  return out;
}

nlohmann::ordered_json stages_json(const recog::RecognitionTimes& ms) {
  return {{"find", ms.find},
          {"prestage", ms.prestage},
          {"sift", ms.sift},
          {"initialise", ms.initialise},
          {"refine", ms.refine}};
}

void draw_recognition(std::span<std::uint8_t> rgb, const lf::Intrinsics& k,
                      const recog::Recognition& r, LoadedRecogniser& loaded) {
  lf::ViewImage view(k.pixels());
  if (loaded.synthesisers[r.class_id]->render(k, r.pose, view.buffers())) {
    for (std::size_t i = 0; i < k.pixels(); ++i) {
      for (std::size_t c = 0; view.mask[i] != 0 && c < 3; ++c) {
        rgb[3 * i + c] = static_cast<std::uint8_t>((rgb[3 * i + c] + 3 * view.rgb[3 * i + c]) / 4);
      }
    }
  }
  const auto& o = loaded.database->objects()[r.class_id];
  // The overlay's only error is a frame of another size, which the caller's k rules out.
  const auto drawn = draw_pose_overlay(rgb, k, r.pose, o.radius, {255, 255, 0}, o.centre);
  LFR_ASSERT(drawn.has_value(), "the frame is k's size");
}

}  // namespace lfr::tools
