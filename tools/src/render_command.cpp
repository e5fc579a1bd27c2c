// lfr render: one view of a light field, as PNG (colour, and optionally depth and mask).
#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli_options.hpp"
#include "cli_values.hpp"
#include "command.hpp"
#include "render_backend.hpp"

namespace lfr::tools {
namespace {

struct RenderArgs {
  std::string lf;
  ImageSize size{128, 128};
  std::optional<std::array<float, 4>> k;
  std::optional<std::array<float, 6>> pose;
  lf::RenderMode mode = lf::RenderMode::fast;
  Backend backend = Backend::cpu;
  std::string out;
  std::string depth_out;
  std::string mask_out;
  bool json = false;
};

int run_render(const RenderArgs& a) {
  lf::RenderSettings settings;
  settings.warp = a.mode == lf::RenderMode::warp;  // its levels of detail are made only for it
  lf::GlesRendererOptions capacity{a.size.width, a.size.height, 1};
  capacity.modes = lf::mode_bit(a.mode);  // the one program it renders with
  auto opened = open_light_field(a.lf, a.backend, settings, capacity, "lfr render");
  if (!opened) {
    return 1;
  }
  auto& renderer = opened->renderer;
  const auto& info = opened->file->info();
  lf::Pose pose = pose_towards_centre(info, {0.0f, 0.0f, -1.0f}, 2.0f * info.camera_radius);
  if (a.pose) {
    const auto& p = *a.pose;
    pose = lf::Pose::from_axis_angle({p[0], p[1], p[2]}, {p[3], p[4], p[5]});
  }
  lf::Intrinsics k = framing_intrinsics(info, pose, a.size.width, a.size.height);
  if (a.k) {
    k.fx = (*a.k)[0];
    k.fy = (*a.k)[1];
    k.cx = (*a.k)[2];
    k.cy = (*a.k)[3];
  }
  std::vector<std::uint8_t> rgb(k.pixels() * 3);
  std::vector<float> depth(k.pixels());
  std::vector<std::uint8_t> mask(k.pixels());
  const auto start = std::chrono::steady_clock::now();
  if (auto ok = renderer.render(k, pose, a.mode, {rgb, depth, mask}); !ok) {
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
    nlohmann::ordered_json j = {{"mode", lf::name(a.mode)},
                                {"backend", renderer.name()},
                                {"gl", renderer.gl()},
                                {"fallback", renderer.fallback()},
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
    std::cout << "wrote " << a.out << " (" << k.width << "x" << k.height << ", " << lf::name(a.mode)
              << " on " << renderer.name() << ", " << covered << " pixels covered, " << ms
              << " ms)\n";
  }
  return 0;
}

}  // namespace

Command add_render_command(CLI::App& lfr) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* app = lfr.add_subcommand("render", "Render a view of a light field to PNG");
  app->add_option("--lf", args->lf, "Light field file")->required();
  add_size_option(*app, "--size", args->size, "Image size");
  add_numbers_option<4>(*app, "--K", args->k,
                        "Intrinsics fx,fy,cx,cy in pixels (default: frames the object)",
                        "fx,fy,cx,cy in pixels with positive focal lengths",
                        [](const std::array<float, 4>& k) { return k[0] > 0.0f && k[1] > 0.0f; });
  add_numbers_option<6>(*app, "--pose", args->pose,
                        "Model-to-camera pose rx,ry,rz,tx,ty,tz: axis-angle (radians), metres "
                        "(default: looking at the object along +z)",
                        "rx,ry,rz,tx,ty,tz (axis-angle radians, metres)");
  add_enum_option(*app, "--mode", args->mode, "Rendering");
  add_backend_option(*app, args->backend);
  app->add_option("--out", args->out, "Colour image (PNG)")->required();
  app->add_option("--depth-out", args->depth_out, "Depth image (16-bit PNG, millimetres)");
  app->add_option("--mask-out", args->mask_out, "Coverage mask (8-bit PNG)");
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_render(*args); }};
}

}  // namespace lfr::tools
