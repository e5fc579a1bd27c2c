// lfr acquire: builds a light field file from a mesh.
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "cli_options.hpp"
#include "command.hpp"
#include "lfr/lf/geometry/icosphere.hpp"
#include "lfr/lf/offline/acquisition.hpp"
#include "lfr/lf/offline/codec_encoder.hpp"
#include "lfr/lf/storage/light_field_file.hpp"
#include "mesh_loader.hpp"
#include "progress_bar.hpp"

namespace lfr::tools {
namespace {

struct AcquireArgs {
  std::string model;
  float scale = 1.0f;
  std::string name;
  std::uint32_t cameras = 642;
  std::uint32_t resolution = 256;
  lf::Codec codec = lf::Codec::raw;
  std::string out;
  float camera_distance = 2.0f;
  float depth_noise = 0.0f;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  bool json = false;
};

int level_for_cameras(std::uint32_t cameras) {
  for (int level = 0; level <= lf::kMaxIcosphereLevel; ++level) {
    if (lf::icosphere_vertex_count(level) == cameras) {
      return level;
    }
  }
  return -1;
}

int run_acquire(const AcquireArgs& a) {
  const int level = level_for_cameras(a.cameras);  // checked by the option
  const auto start = std::chrono::steady_clock::now();
  auto mesh = load_mesh(a.model, a.scale);
  if (!mesh) {
    std::cerr << "lfr acquire: " << mesh.error() << '\n';
    return 1;
  }
  lf::AcquisitionOptions options;
  options.level = level;
  options.resolution = a.resolution;
  options.codec = lf::Codec::raw;  // acquired raw, then encoded
  options.camera_distance = a.camera_distance;
  options.depth_noise = a.depth_noise;
  options.seed = a.seed;
  options.threads = a.threads;
  options.source_scale = a.scale;
  options.name = a.name.empty() ? std::filesystem::path(a.model).stem().string() : a.name;
  if (options.name.size() >= lf::kLightFieldNameCapacity) {
    options.name.resize(lf::kLightFieldNameCapacity - 1);
  }
  ProgressBar bar("acquire " + options.name, "cameras");
  options.progress = [&bar](std::uint32_t done, std::uint32_t total) { bar.update(done, total); };
  auto lf = lf::acquire(*mesh, options);
  bar.finish();
  if (!lf) {
    std::cerr << "lfr acquire: " << lf::message(lf.error()) << '\n';
    return 1;
  }
  lf::LightFieldInfo info_out = lf->info;
  lf::EncodedMaps maps;
  double encode_seconds = 0.0;
  if (a.codec != lf::Codec::raw) {
    const auto t0 = std::chrono::steady_clock::now();
    ProgressBar encoding("encode " + options.name + " as " + std::string(lf::name(a.codec)),
                         "cameras");
    auto encoded = lf::encode_maps(
        a.codec, lf->info.resolution, lf->info.cameras, lf->colour, lf->depth, a.threads,
        [&encoding](std::uint32_t done, std::uint32_t total) { encoding.update(done, total); });
    encoding.finish();
    if (!encoded) {
      std::cerr << "lfr acquire: cannot encode " << lf::name(a.codec) << ": "
                << lf::message(encoded.error()) << '\n';
      return 1;
    }
    maps = std::move(*encoded);
    encode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    info_out.codec = a.codec;
  } else {
    maps.colour = std::move(lf->colour);
    maps.depth = std::move(lf->depth);
  }
  if (auto written = lf::write_light_field(a.out, info_out, maps.colour, maps.depth); !written) {
    std::cerr << "lfr acquire: cannot write " << a.out << ": " << lf::message(written.error())
              << '\n';
    return 1;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto bytes = std::filesystem::file_size(a.out);
  const auto& info = info_out;
  if (a.json) {
    nlohmann::ordered_json j = {
        {"cameras", info.cameras},
        {"resolution", info.resolution},
        {"codec", std::string(lf::name(info.codec))},
        {"bytes", bytes},
        {"seconds", seconds},
        {"encode_seconds", encode_seconds},
        {"name", std::string(info.object_name())},
        {"object_radius_m", info.object_radius},
        {"camera_radius_m", info.camera_radius},
        {"max_angle_deg", info.max_angle * 180.0f / std::numbers::pi_v<float>},
        {"triangles", mesh->triangles.size()},
    };
    std::cout << j.dump() << '\n';
  } else {
    std::cout << "wrote " << a.out << ": " << info.cameras << " cameras, " << info.resolution << "x"
              << info.resolution << " " << lf::name(info.codec) << ", " << bytes
              << " bytes, object radius " << info.object_radius << " m, in " << seconds << " s\n";
  }
  return 0;
}

}  // namespace

Command add_acquire_command(CLI::App& lfr) {
  auto args = std::make_shared<AcquireArgs>();
  CLI::App* app = lfr.add_subcommand("acquire", "Build a light field (.lf) from a textured mesh");
  app->add_option("--model", args->model, "Mesh file: OBJ (+MTL, textures) or PLY")->required();
  app->add_option("--scale", args->scale, "Metres per model unit")->capture_default_str();
  app->add_option("--name", args->name, "Object name stored in the file (default: file stem)");
  app->add_option("--cameras", args->cameras, "Camera count: 12, 42, 162, 642, 2562 or 10242")
      ->check(CLI::Validator(
          [](const std::string& v) {
            const auto n = std::strtoul(v.c_str(), nullptr, 10);
            return n <= UINT32_MAX && level_for_cameras(static_cast<std::uint32_t>(n)) >= 0
                       ? std::string()
                       : std::string("must be one of 12, 42, 162, 642, 2562, 10242");
          },
          "CAMERAS"))
      ->capture_default_str();
  app->add_option("--res", args->resolution, "Parabolic map resolution (texels per side)")
      ->check(CLI::Range(64u, 512u))
      ->check([](const std::string& v) {
        return std::stoul(v) % 4 == 0 ? std::string() : std::string("must be a multiple of 4");
      })
      ->capture_default_str();
  add_enum_option(*app, "--codec", args->codec, "Map codec (dxt3 is the paper's)");
  app->add_option("--out", args->out, "Output light field file")->required();
  app->add_option("--camera-distance", args->camera_distance,
                  "Camera-sphere radius in object radii (> 1)")
      ->check(CLI::Range(1.05f, 100.0f))
      ->capture_default_str();
  app->add_option("--depth-noise", args->depth_noise,
                  "ToF-like depth noise: sigma in metres at 1 m (grows with depth^2)")
      ->check(CLI::Range(0.0f, 1.0f))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the depth noise")->capture_default_str();
  app->add_option("--threads", args->threads, "Worker threads (0: all cores)")
      ->capture_default_str();
  app->add_flag("--json", args->json, "Print one JSON object with the result");
  return {app, [args] { return run_acquire(*args); }};
}

}  // namespace lfr::tools
