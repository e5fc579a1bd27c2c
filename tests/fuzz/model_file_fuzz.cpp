// libFuzzer target: the model-file loaders (every .lfm kind, the object database included)
// must reject any malformed input with an error value and never crash, read out of bounds or
// hang; what they accept must be usable. Built by the `fuzz` preset (clang), where checksums
// are not enforced so that mutations reach the checks behind them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/match/model_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto bytes = std::as_bytes(std::span(data, size));
  static_cast<void>(lfr::recog::model_kind(bytes));
  if (const auto forest = lfr::recog::parse_forest(bytes)) {
    static_cast<void>(forest->classify({0.5f, 0.25f, 0.75f}));
  }
  if (auto views = lfr::recog::parse_views(bytes)) {
    auto model = lfr::recog::HistogramPrestage::train(*views);
    if (model) {
      std::array<lfr::recog::Candidate, 4> top{};
      static_cast<void>(model->classify(views->front().histogram, top));
    }
  }
  if (auto database = lfr::recog::parse_database(bytes)) {
    std::array<lfr::recog::Descriptor, 1> query{};
    std::memcpy(query[0].data(), database->descriptor(0), query[0].size());
    std::array<lfr::recog::Match, 1> out{};
    static_cast<void>(database->match(query, {}, 0.8f, out));
  }
  if (auto objects = lfr::recog::parse_object_database(bytes)) {
    const auto& v = objects->views().front();
    static_cast<void>(objects->find_view(v.class_id, v.view_id));
    static_cast<void>(objects->class_views(v.class_id));
    if (objects->has_descriptors()) {
      std::array<lfr::recog::Descriptor, 1> query{};
      std::memcpy(query[0].data(), objects->descriptors().descriptor(0), query[0].size());
      std::array<lfr::recog::Match, 1> out{};
      static_cast<void>(objects->descriptors().match(query, {}, 0.8f, out));
    }
  }
  return 0;
}
