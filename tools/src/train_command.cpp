// lfr train: the recogniser's object database from light fields.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <thread>

#include "command.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/offline/object_trainer.hpp"
#include "progress_bar.hpp"

namespace lfr::tools {
namespace {

struct TrainArgs {
  std::vector<std::string> light_fields;
  std::string out;
  recog::TrainOptions options;
  unsigned threads = 0;
  bool json = false;
};

// Per object: its views' feature counts, with and without a 3D point.
nlohmann::ordered_json object_summary(const recog::ObjectDatabase& db, std::uint16_t c) {
  const auto& d = db.descriptors();
  std::size_t features = 0;
  std::size_t with_point = 0;
  if (db.has_descriptors()) {
    const auto [first, last] = d.class_range(c);
    features = last - first;
    for (std::size_t i = first; i < last; ++i) {
      with_point += d.has_point(i) ? 1U : 0U;
    }
  }
  const auto [vf, vl] = db.class_views(c);
  const recog::DatabaseObject& o = db.objects()[c];
  return {{"name", o.name},       {"light_field_id", o.light_field_id},
          {"radius_m", o.radius}, {"views", vl - vf},
          {"features", features}, {"features_with_point", with_point}};
}

int run_train(TrainArgs a) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<lf::LightFieldFile> files;
  files.reserve(a.light_fields.size());
  std::vector<recog::TrainingObject> objects;
  for (const std::string& path : a.light_fields) {
    auto lf = lf::LightFieldFile::open(path);
    if (!lf) {
      std::cerr << "lfr train: " << path << ": " << lf::message(lf.error()) << '\n';
      return 1;
    }
    files.push_back(std::move(*lf));
    std::string name(files.back().info().object_name());
    if (name.empty()) {
      name = std::filesystem::path(path).stem().string();
    }
    objects.push_back({&files.back(), name});
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (objects[i].name == objects[j].name) {
        std::cerr << "lfr train: " << a.light_fields[j] << " and " << a.light_fields[i]
                  << " both hold an object named '" << objects[i].name << "'\n";
        return 1;
      }
    }
  }
  a.options.threads =
      a.threads != 0 ? a.threads : std::max(1U, std::thread::hardware_concurrency());
  ProgressBar bar("train", "views");
  auto db = recog::train_objects(
      objects, a.options, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  bar.finish();
  if (!db) {
    std::cerr << "lfr train: " << recog::message(db.error()) << '\n';
    return 1;
  }
  const std::string bytes = recog::serialise_object_database(*db);
  {
    std::ofstream file(a.out, std::ios::binary | std::ios::trunc);
    file << bytes;
    if (!file.flush()) {
      std::cerr << "lfr train: cannot write " << a.out << '\n';
      return 1;
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::ordered_json per_object = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < db->objects().size(); ++c) {
    per_object.push_back(object_summary(*db, static_cast<std::uint16_t>(c)));
  }
  const std::size_t features = db->has_descriptors() ? db->descriptors().size() : 0;
  if (a.json) {
    nlohmann::ordered_json j = {{"out", a.out},
                                {"objects", per_object},
                                {"views", db->views().size()},
                                {"features", features},
                                {"view_size", a.options.view_size},
                                {"bytes", bytes.size()},
                                {"threads", a.options.threads},
                                {"seconds", seconds}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << "wrote " << a.out << ": " << db->objects().size() << " objects, "
              << db->views().size() << " views, " << features << " features, " << bytes.size()
              << " bytes, in " << seconds << " s\n";
    for (const auto& o : per_object) {
      std::cout << "  " << o["name"].get<std::string>() << ": " << o["views"] << " views, "
                << o["features"] << " features (" << o["features_with_point"]
                << " with a 3D point)\n";
    }
  }
  return 0;
}

}  // namespace

Command add_train_command(CLI::App& lfr) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* app = lfr.add_subcommand(
      "train", "Build the recogniser's object database (.lfm) from light fields");
  app->add_option("--lf", args->light_fields, "Light field of an object (repeat for several)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--out", args->out, "Output database file")->required();
  app->add_option("--views", args->options.views, "Viewpoints per object, spread over a sphere")
      ->check(CLI::Range(1u, 65535u))
      ->capture_default_str();
  app->add_option("--size", args->options.view_size, "Side of each training view, pixels")
      ->check(CLI::Range(32u, 2048u))
      ->capture_default_str();
  app->add_option("--features", args->options.features_per_view,
                  "SIFT keypoints kept per view, the strongest")
      ->check(CLI::Range(1u, 100000u))
      ->capture_default_str();
  app->add_option("--threads", args->threads, "Worker threads (0: all cores)")
      ->check(CLI::Range(0u, 64u))
      ->capture_default_str();
  app->add_flag("--json", args->json, "Print one JSON object with the result");
  return {app, [args] { return run_train(*args); }};
}

}  // namespace lfr::tools
