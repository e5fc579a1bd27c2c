// lfr inspect: what a light field file holds, as text or JSON, and its maps as a picture.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "command.hpp"
#include "lfr/lf/storage/codec.hpp"
#include "lfr/lf/storage/light_field_file.hpp"

namespace lfr::tools {
namespace {

struct InspectArgs {
  std::string lf;
  std::string maps;
  std::uint32_t count = 16;
  bool json = false;
};

// Colour map above its depth map (near = bright, empty = blue), for `count` cameras spread
// over the file, in a grid.
// One camera's maps decoded to RGB8 + uint16 depth codes, whatever the codec.
struct DecodedMaps {
  std::vector<std::uint8_t> rgb;
  std::vector<std::uint16_t> depth;
};

DecodedMaps decode_camera(const lf::LightFieldFile& file, std::uint32_t cam) {
  const std::size_t texels = std::size_t{file.info().resolution} * file.info().resolution;
  DecodedMaps m{std::vector<std::uint8_t>(texels * 3), std::vector<std::uint16_t>(texels)};
  lf::decode_maps(file.info().codec, file.info().resolution, file.colour_map(cam),
                  file.depth_map(cam), m.rgb, m.depth);
  return m;
}

bool write_mosaic(const lf::LightFieldFile& file, const std::string& path, std::uint32_t count) {
  const auto& info = file.info();
  const int r = static_cast<int>(info.resolution);
  count = std::clamp<std::uint32_t>(count, 1, info.cameras);
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  const int rows = (static_cast<int>(count) + columns - 1) / columns;
  cv::Mat mosaic(rows * 2 * r, columns * r, CV_8UC3, cv::Scalar(40, 40, 40));
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint32_t cam =
        static_cast<std::uint32_t>(static_cast<std::uint64_t>(k) * info.cameras / count);
    const DecodedMaps maps = decode_camera(file, cam);
    const int ox = static_cast<int>(k) % columns * r;
    const int oy = static_cast<int>(k) / columns * 2 * r;
    for (int y = 0; y < r; ++y) {
      for (int x = 0; x < r; ++x) {
        const std::size_t i =
            static_cast<std::size_t>(y) * static_cast<std::size_t>(r) + static_cast<std::size_t>(x);
        auto& c = mosaic.at<cv::Vec3b>(oy + y, ox + x);
        c = cv::Vec3b(maps.rgb[i * 3 + 2], maps.rgb[i * 3 + 1], maps.rgb[i * 3 + 0]);
        const std::uint16_t code = maps.depth[i];
        auto& d = mosaic.at<cv::Vec3b>(oy + r + y, ox + x);
        if (code == lf::kDepthEmpty) {
          d = cv::Vec3b(90, 30, 0);
        } else {
          const auto v = static_cast<std::uint8_t>(255 - code * 255 / lf::kDepthMaxCode);
          d = cv::Vec3b(v, v, v);
        }
      }
    }
  }
  return cv::imwrite(path, mosaic);
}

int run_inspect(const InspectArgs& a) {
  auto file = lf::LightFieldFile::open(a.lf);
  if (!file) {
    std::cerr << "lfr inspect: " << a.lf << ": " << lf::message(file.error()) << '\n';
    return 1;
  }
  const auto& info = file->info();
  std::uint64_t covered = 0;
  std::uint64_t texels = 0;
  for (std::uint32_t cam = 0; cam < info.cameras; ++cam) {
    const DecodedMaps maps = decode_camera(*file, cam);
    for (const std::uint16_t code : maps.depth) {
      covered += code != lf::kDepthEmpty ? 1 : 0;
    }
    texels += maps.depth.size();
  }
  const double coverage = static_cast<double>(covered) / static_cast<double>(texels);
  if (a.json) {
    nlohmann::ordered_json j = {
        {"name", std::string(info.object_name())},
        {"cameras", info.cameras},
        {"level", info.level},
        {"resolution", info.resolution},
        {"codec", std::string(lf::name(info.codec))},
        {"bytes", file->file_bytes()},
        {"object_radius_m", info.object_radius},
        {"camera_radius_m", info.camera_radius},
        {"centre_m", {info.centre.x, info.centre.y, info.centre.z}},
        {"scale_m_per_unit", info.scale},
        {"max_angle_deg", info.max_angle * 180.0f / std::numbers::pi_v<float>},
        {"depth_range_m", {info.depth_near, info.depth_far}},
        {"texel_coverage", coverage},
    };
    std::cout << j.dump() << '\n';
  } else {
    std::cout << a.lf << ": \"" << info.object_name() << "\", " << info.cameras
              << " cameras (level " << info.level << "), " << info.resolution << "x"
              << info.resolution << " " << lf::name(info.codec) << ", " << file->file_bytes()
              << " bytes\n"
              << "  object radius " << info.object_radius << " m, cameras at " << info.camera_radius
              << " m, cone " << info.max_angle * 180.0f / std::numbers::pi_v<float> << " deg\n"
              << "  " << coverage * 100.0 << " % of texels see the object\n";
  }
  if (!a.maps.empty()) {
    if (!write_mosaic(*file, a.maps, a.count)) {
      std::cerr << "lfr inspect: cannot write " << a.maps << '\n';
      return 1;
    }
    if (!a.json) {
      std::cout << "  maps of " << std::min(a.count, info.cameras) << " cameras in " << a.maps
                << '\n';
    }
  }
  return 0;
}

}  // namespace

Command add_inspect_command(CLI::App& lfr) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* app = lfr.add_subcommand("inspect", "Show what a light field file holds");
  app->add_option("--lf", args->lf, "Light field file")->required();
  app->add_option("--maps", args->maps, "Write colour and depth maps of some cameras to this PNG");
  app->add_option("--count", args->count, "How many cameras --maps shows")
      ->check(CLI::Range(1u, 10242u))
      ->capture_default_str();
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_inspect(*args); }};
}

}  // namespace lfr::tools
