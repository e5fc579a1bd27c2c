// lfr render: one view of a light field, as PNG (colour, and optionally depth and mask).
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli_values.hpp"
#include "lfr/lf/light_field_file.hpp"
#include "render_backend.hpp"
#include "subcommand.hpp"

namespace lfr::tools {
namespace {

struct RenderArgs {
  std::string lf;
  std::string size = "128x128";
  std::string k;
  std::string pose;
  std::string mode = "fast";
  std::string backend = "cpu";
  std::string out;
  std::string depth_out;
  std::string mask_out;
  bool json = false;
};

int run_render(const RenderArgs& a) {
  const auto size = parse_size(a.size);
  if (!size) {
    std::cerr << "lfr render: --size must be WIDTHxHEIGHT, e.g. 128x128\n";
    return 2;
  }
  const auto mode = lf::render_mode_from_name(a.mode);
  if (!mode) {
    std::cerr << "lfr render: --mode must be naive, paper or fast\n";
    return 2;
  }
  auto file = lf::LightFieldFile::open(a.lf);
  if (!file) {
    std::cerr << "lfr render: " << a.lf << ": " << lf::message(file.error()) << '\n';
    return 1;
  }
  const auto& info = file->info();
  lf::Pose pose = pose_towards_centre(info, {0.0f, 0.0f, -1.0f}, 2.0f * info.camera_radius);
  if (!a.pose.empty()) {
    const auto p = parse_numbers<6>(a.pose);
    if (!p) {
      std::cerr << "lfr render: --pose must be rx,ry,rz,tx,ty,tz (axis-angle radians, metres)\n";
      return 2;
    }
    pose = lf::Pose::from_axis_angle({(*p)[0], (*p)[1], (*p)[2]}, {(*p)[3], (*p)[4], (*p)[5]});
  }
  lf::Intrinsics k = framing_intrinsics(info, pose, (*size)[0], (*size)[1]);
  if (!a.k.empty()) {
    const auto v = parse_numbers<4>(a.k);
    if (!v || (*v)[0] <= 0.0f || (*v)[1] <= 0.0f) {
      std::cerr << "lfr render: --K must be fx,fy,cx,cy with positive focal lengths (pixels)\n";
      return 2;
    }
    k.fx = (*v)[0];
    k.fy = (*v)[1];
    k.cx = (*v)[2];
    k.cy = (*v)[3];
  }
  auto renderer =
      RenderBackend::open(*file, a.backend, {}, {k.width, k.height, 1}, "lfr render", std::cerr);
  if (!renderer) {
    std::cerr << "lfr render: " << renderer.error() << '\n';
    return 1;
  }
  std::vector<std::uint8_t> rgb(k.pixels() * 3);
  std::vector<float> depth(k.pixels());
  std::vector<std::uint8_t> mask(k.pixels());
  const auto start = std::chrono::steady_clock::now();
  if (auto ok = renderer->render(k, pose, *mode, {rgb, depth, mask}); !ok) {
    std::cerr << "lfr render: " << lf::message(ok.error()) << '\n';
    return 1;
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!write_rgb_png(a.out, rgb, k.width, k.height) ||
      (!a.depth_out.empty() && !write_depth_png(a.depth_out, depth, k.width, k.height)) ||
      (!a.mask_out.empty() && !write_mask_png(a.mask_out, mask, k.width, k.height))) {
    std::cerr << "lfr render: cannot write the output images\n";
    return 1;
  }
  std::size_t covered = 0;
  for (auto m : mask) {
    covered += m != 0 ? 1 : 0;
  }
  if (a.json) {
    nlohmann::ordered_json j = {{"mode", a.mode},
                                {"backend", renderer->name()},
                                {"gl", renderer->gl()},
                                {"fallback", renderer->fallback()},
                                {"width", k.width},
                                {"height", k.height},
                                {"fx", k.fx},
                                {"fy", k.fy},
                                {"cx", k.cx},
                                {"cy", k.cy},
                                {"ms", ms},
                                {"covered_pixels", covered}};
    std::cout << j.dump() << '\n';
  } else {
    std::cout << "wrote " << a.out << " (" << k.width << "x" << k.height << ", " << a.mode << " on "
              << renderer->name() << ", " << covered << " pixels covered, " << ms << " ms)\n";
  }
  return 0;
}

}  // namespace

Subcommand add_render_command(CLI::App& lfr) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* app = lfr.add_subcommand("render", "Render a view of a light field to PNG");
  app->add_option("--lf", args->lf, "Light field file")->required();
  app->add_option("--size", args->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  app->add_option("--K", args->k, "Intrinsics fx,fy,cx,cy in pixels (default: frames the object)");
  app->add_option("--pose", args->pose,
                  "Model-to-camera pose rx,ry,rz,tx,ty,tz: axis-angle (radians), metres "
                  "(default: looking at the object along +z)");
  app->add_option("--mode", args->mode, "naive, paper or fast")->capture_default_str();
  add_backend_option(*app, args->backend);
  app->add_option("--out", args->out, "Colour image (PNG)")->required();
  app->add_option("--depth-out", args->depth_out, "Depth image (16-bit PNG, millimetres)");
  app->add_option("--mask-out", args->mask_out, "Coverage mask (8-bit PNG)");
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_render(*args); }};
}

}  // namespace lfr::tools
