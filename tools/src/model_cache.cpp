#include "model_cache.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <thread>

#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "lfr/platform/crc32c.hpp"
#include "lfr/recog/database/object_database.hpp"
#include "lfr/recog/offline/object_trainer.hpp"
#include "mesh_loader.hpp"
#include "progress_bar.hpp"

namespace lfr::tools {
namespace {

namespace fs = std::filesystem;

bool is_model(const fs::path& p) {
  return fs::is_regular_file(p) && (p.extension() == ".obj" || p.extension() == ".ply");
}

std::string hex_of(const std::string& key) {
  std::ostringstream s;
  s << std::hex << std::setw(8) << std::setfill('0')
    << crc32c(std::as_bytes(std::span(key.data(), key.size())));
  return s.str();
}

// What the cache key of a file holds: its absolute path, size and modification time.
std::string file_key(const std::string& path) {
  std::error_code ec;
  const auto abs = fs::absolute(path, ec).string();
  const auto size = fs::file_size(path, ec);
  const auto time = fs::last_write_time(path, ec).time_since_epoch().count();
  return abs + "|" + std::to_string(size) + "|" + std::to_string(time);
}

int level_of(std::uint32_t cameras) {
  for (int level = 0; level <= lf::kMaxIcosphereLevel; ++level) {
    if (lf::icosphere_vertex_count(level) == cameras) {
      return level;
    }
  }
  return -1;
}

}  // namespace

std::vector<std::filesystem::path> sorted_entries(const std::filesystem::path& folder) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

expected<std::vector<std::string>, std::string> find_models(const std::vector<std::string>& specs) {
  std::vector<std::string> out;
  for (const std::string& spec : specs) {
    const fs::path p(spec);
    if (is_model(p)) {
      out.push_back(p.string());
      continue;
    }
    if (!fs::is_directory(p)) {
      return unexpected(spec + " is neither a mesh (.obj, .ply) nor a folder");
    }
    for (const fs::path& e : sorted_entries(p)) {
      if (is_model(e)) {
        out.push_back(e.string());
      } else if (fs::is_directory(e)) {
        const std::vector<fs::path> inner = sorted_entries(e);
        const auto first = std::find_if(inner.begin(), inner.end(), is_model);
        if (first != inner.end()) {
          out.push_back(first->string());
        }
      }
    }
  }
  if (out.empty()) {
    return unexpected(std::string("no meshes (.obj, .ply) found"));
  }
  return out;
}

std::string model_name(const std::string& path) {
  const fs::path p(path);
  const fs::path folder = p.parent_path();
  std::size_t models = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    models += is_model(e.path()) ? 1U : 0U;
  }
  std::string name =
      models == 1 && !folder.filename().empty() ? folder.filename().string() : p.stem().string();
  name.resize(std::min(name.size(), lf::kLightFieldNameCapacity - 1));
  return name;
}

expected<std::string, std::string> cached_light_field(const std::string& model,
                                                      std::uint32_t cameras,
                                                      std::uint32_t resolution,
                                                      const std::string& cache_dir) {
  const int level = level_of(cameras);
  if (level < 0) {
    return unexpected("no icosphere has " + std::to_string(cameras) + " cameras");
  }
  const std::string key =
      file_key(model) + "|" + std::to_string(cameras) + "|" + std::to_string(resolution) + "|lf1";
  const fs::path out = fs::path(cache_dir) / (model_name(model) + "-" + hex_of(key) + ".lf");
  if (fs::exists(out) && lf::LightFieldFile::open(out.string())) {
    return out.string();
  }
  auto mesh = load_mesh(model, 1.0f);
  if (!mesh) {
    return unexpected(model + ": " + mesh.error());
  }
  lf::AcquisitionOptions options;
  options.level = level;
  options.resolution = resolution;
  options.threads = std::max(1U, std::thread::hardware_concurrency());
  options.name = model_name(model);
  ProgressBar bar("acquire " + options.name, "cameras");
  options.progress = [&bar](std::uint32_t done, std::uint32_t total) { bar.update(done, total); };
  auto lf = lf::acquire(*mesh, options);
  bar.finish();
  if (!lf) {
    return unexpected(model + ": " + std::string(lf::message(lf.error())));
  }
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  if (!lf::write_light_field(out.string(), lf->info, lf->colour, lf->depth)) {
    return unexpected("cannot write " + out.string());
  }
  return out.string();
}

expected<std::string, std::string> cached_database(const std::vector<std::string>& light_fields,
                                                   std::uint32_t views, std::uint32_t view_size,
                                                   const std::string& cache_dir) {
  std::vector<lf::LightFieldFile> files;
  files.reserve(light_fields.size());
  // Appended piece by piece: GCC 12 at -O3 takes `"..." + std::string&&` in a unity build for
  // an overlapping memcpy (-Wrestrict, a false positive).
  std::string key = "db1|";
  key += std::to_string(views);
  key += '|';
  key += std::to_string(view_size);
  for (const std::string& path : light_fields) {
    auto lf = lf::LightFieldFile::open(path);
    if (!lf) {
      return unexpected(path + ": " + std::string(lf::message(lf.error())));
    }
    key += '|';
    key += std::to_string(lf->identity());
    files.push_back(std::move(*lf));
  }
  const fs::path out = fs::path(cache_dir) / ("objects-" + hex_of(key) + ".lfm");
  if (fs::exists(out) && recog::load_object_database(out.string())) {
    return out.string();
  }
  std::vector<recog::TrainingObject> objects;
  objects.reserve(files.size());
  for (const auto& f : files) {
    objects.push_back({&f, ""});
  }
  recog::TrainOptions options;
  options.views = views;
  options.view_size = view_size;
  options.threads = std::max(1U, std::thread::hardware_concurrency());
  ProgressBar bar("train", "views");
  auto db = recog::train_objects(
      objects, options, [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
  bar.finish();
  if (!db) {
    return unexpected("training failed: " + std::string(recog::message(db.error())));
  }
  std::ofstream file(out, std::ios::binary | std::ios::trunc);
  file << recog::serialise_object_database(*db);
  if (!file.flush()) {
    return unexpected("cannot write " + out.string());
  }
  return out.string();
}

}  // namespace lfr::tools
