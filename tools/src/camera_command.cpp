// lfr camera: stream from a GigE Vision camera, or from the simulated rig (the fake camera
// behind a lossy, resending network), and report what happened to every frame: completed,
// or dropped and why; packets missing and resent; reconnects; the frame rate. With
// --simulate every completed frame is also checked byte for byte against what the simulated
// camera was showing (the test pattern, or the picture given with --image), --unplug-after
// unplugs the simulated camera for a while to show the reconnect, and --save writes the last
// frame as a PNG.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_values.hpp"
#include "lfr/hal/debayer.hpp"
#include "lfr/hal/gige_camera.hpp"
#include "lfr/hal/sim/still_image_scene.hpp"
#include "lfr/hal/sim/test_pattern.hpp"
#include "lfr/platform/build_config.hpp"
#include "median.hpp"
#include "progress_bar.hpp"
#include "subcommand.hpp"
#if LFR_WITH_ARAVIS
#include "lfr/hal/sim/gige_simulator.hpp"
#endif

namespace lfr::tools {
namespace {

struct CameraArgs {
  std::string device;
  std::string interface_address;
  std::string discovery_address;
  bool simulate = false;
  double loss = 0.0;
  std::uint64_t seed = 1;
  std::uint64_t frames = 300;
  std::string size = "640x480";
  std::string format = "mono8";
  double rate = 30.0;
  std::size_t buffers = 8;
  std::uint64_t unplug_after = 0;
  std::uint32_t unplug_ms = 1500;
  std::string image;
  std::string save;
  bool json = false;
};

// The picture at `path` as RGB8, or nothing.
std::optional<hal::StillImageScene> load_scene(const std::string& path) {
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) {
    return std::nullopt;
  }
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  auto scene = hal::StillImageScene::create({rgb.data, rgb.total() * 3},
                                            static_cast<std::uint32_t>(rgb.cols),
                                            static_cast<std::uint32_t>(rgb.rows));
  if (!scene) {
    return std::nullopt;
  }
  return std::move(*scene);
}

// A delivered frame as a PNG (Bayer debayered first).
bool save_png(const std::string& path, const std::vector<std::byte>& data, std::uint32_t w,
              std::uint32_t h, hal::PixelFormat f) {
  const int rows = static_cast<int>(h);
  const int cols = static_cast<int>(w);
  auto* bytes = const_cast<std::byte*>(data.data());
  cv::Mat out;
  switch (f) {
    case hal::PixelFormat::mono8:
      out = cv::Mat(rows, cols, CV_8UC1, bytes).clone();
      break;
    case hal::PixelFormat::mono16:
      out = cv::Mat(rows, cols, CV_16UC1, bytes).clone();
      break;
    case hal::PixelFormat::bgr8:
      out = cv::Mat(rows, cols, CV_8UC3, bytes).clone();
      break;
    case hal::PixelFormat::rgb8:
      cv::cvtColor(cv::Mat(rows, cols, CV_8UC3, bytes), out, cv::COLOR_RGB2BGR);
      break;
    case hal::PixelFormat::bayer_rg8: {
      std::vector<std::uint8_t> rgb(std::size_t{w} * h * 3);
      if (!hal::debayer_rggb({reinterpret_cast<const std::uint8_t*>(data.data()), data.size()}, w,
                             h, w, rgb)) {
        return false;
      }
      cv::cvtColor(cv::Mat(rows, cols, CV_8UC3, rgb.data()), out, cv::COLOR_RGB2BGR);
      break;
    }
    default:
      return false;
  }
  return cv::imwrite(path, out);
}

std::optional<hal::PixelFormat> parse_format(const std::string& s) {
  for (const hal::PixelFormat f :
       {hal::PixelFormat::mono8, hal::PixelFormat::mono16, hal::PixelFormat::rgb8,
        hal::PixelFormat::bgr8, hal::PixelFormat::bayer_rg8}) {
    if (s == hal::name(f)) {
      return f;
    }
  }
  return std::nullopt;
}

int fail(const std::string& what) {
  std::cerr << "lfr camera: " << what << '\n';
  return 1;
}

int run_camera(const CameraArgs& a) {
  const auto size = parse_size(a.size);
  const auto format = parse_format(a.format);
  if (!size || !format) {
    std::cerr << "lfr camera: --size must be WxH and --format one of mono8, mono16, rgb8, bgr8, "
                 "bayer_rg8\n";
    return 2;
  }
  if (a.simulate == !a.device.empty()) {
    std::cerr << "lfr camera: give either --device ADDRESS or --simulate\n";
    return 2;
  }
  if (!a.simulate && (a.loss != 0.0 || a.unplug_after != 0)) {
    std::cerr << "lfr camera: --loss and --unplug-after need --simulate\n";
    return 2;
  }
  if (!a.image.empty() && !a.simulate) {
    std::cerr << "lfr camera: --image needs --simulate\n";
    return 2;
  }
  if (!(a.loss >= 0.0 && a.loss < 1.0) || a.frames == 0 || !(a.rate > 0.0) || a.buffers == 0) {
    std::cerr << "lfr camera: --loss must be in [0, 1), --frames, --rate and --buffers above 0\n";
    return 2;
  }

  std::optional<hal::StillImageScene> scene;
  if (!a.image.empty()) {
    scene = load_scene(a.image);
    if (!scene) {
      return fail("cannot read the picture " + a.image);
    }
  }
#if LFR_WITH_ARAVIS
  hal::GigeSimulatorOptions sim_options;
  sim_options.packet_loss = a.loss;
  sim_options.seed = a.seed;
  if (scene) {
    sim_options.scene = &hal::StillImageScene::fill;
    sim_options.scene_context = &*scene;
  }
  std::unique_ptr<hal::GigeSimulator> sim;
  if (a.simulate) {
    auto s = hal::GigeSimulator::create(sim_options);
    if (!s) {
      return fail(std::string("cannot start the simulated camera on 127.0.0.1 / 127.0.0.2: ") +
                  std::string(hal::message(s.error())));
    }
    sim = std::move(*s);
  }
#else
  if (a.simulate) {
    return fail("the simulated GigE camera needs Aravis, which this build lacks (lfr --version)");
  }
#endif

  hal::GigeCameraOptions options;
  options.device = a.simulate ? "127.0.0.2" : a.device;
  options.interface_address = a.simulate ? "127.0.0.1" : a.interface_address;
  options.discovery_address = a.discovery_address;
  auto created = hal::GigeCamera::create(options);
  if (!created) {
    return fail(std::string(hal::message(created.error())));
  }
  hal::GigeCamera& cam = **created;
  hal::CameraConfig config;
  config.width = (*size)[0];
  config.height = (*size)[1];
  config.format = *format;
  config.frame_rate_hz = a.rate;
  config.buffers = a.buffers;
  if (auto r = cam.acquire(); !r) {
    return fail(options.device + ": " + std::string(hal::message(r.error())));
  }
  if (auto r = cam.configure(config); !r) {
    return fail(std::string("configure: ") + std::string(hal::message(r.error())));
  }
  if (auto r = cam.start(); !r) {
    return fail(std::string("start: ") + std::string(hal::message(r.error())));
  }

  // What every frame of the picture must be, byte for byte.
  std::vector<std::byte> expected_picture;
  if (scene) {
    expected_picture.resize(std::size_t{config.width} * config.height *
                            hal::bytes_per_pixel(config.format));
    hal::StillImageScene::fill(&*scene, 0, expected_picture, config.width, config.height,
                               config.format);
  }
  std::vector<std::byte> last_frame;
  ProgressBar progress("camera", "frames");
  std::uint64_t popped = 0;
  std::uint64_t intact = 0;
  std::vector<double> intervals_ms;
  std::optional<Timestamp> previous;
  bool unplugged = false;
  std::optional<double> back_to_first_frame_ms;
  std::chrono::steady_clock::time_point plugged_back;
  const auto start = std::chrono::steady_clock::now();
  const auto limit =
      start + std::chrono::duration<double>(static_cast<double>(a.frames) / a.rate * 3.0 + 30.0);
  while (cam.stats().frames.received.value() < a.frames &&
         std::chrono::steady_clock::now() < limit) {
#if LFR_WITH_ARAVIS
    if (sim && !unplugged && a.unplug_after != 0 && popped >= a.unplug_after) {
      sim.reset();
      std::this_thread::sleep_for(std::chrono::milliseconds(a.unplug_ms));
      auto s = hal::GigeSimulator::create(sim_options);
      if (!s) {
        return fail("cannot restart the simulated camera");
      }
      sim = std::move(*s);
      unplugged = true;
      plugged_back = std::chrono::steady_clock::now();
      previous.reset();
    }
#endif
    auto f = cam.pop(std::chrono::milliseconds(200));
    if (!f) {
      continue;
    }
    ++popped;
    // The first frame the camera took after it came back (frames from before may still wait).
    if (unplugged && !back_to_first_frame_ms &&
        to_ns(f->info.host_time) > plugged_back.time_since_epoch().count()) {
      back_to_first_frame_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - plugged_back)
              .count();
    }
    if (previous) {
      intervals_ms.push_back(
          std::chrono::duration<double, std::milli>(f->info.host_time - *previous).count());
    }
    previous = f->info.host_time;
    if (scene) {
      if (std::equal(f->data.begin(), f->data.end(), expected_picture.begin(),
                     expected_picture.end())) {
        ++intact;
      }
    } else if (a.simulate &&
               hal::check_test_pattern(f->data, f->info.width, f->info.height, f->info.format)) {
      ++intact;
    }
    if (!a.save.empty()) {
      last_frame.assign(f->data.begin(), f->data.end());
    }
    if (auto r = cam.release_frame(*f); !r) {
      return fail(std::string("release_frame: ") + std::string(hal::message(r.error())));
    }
    progress.update(std::min(cam.stats().frames.received.value(), a.frames), a.frames);
  }
  progress.finish();
  if (auto r = cam.stop(); !r) {
    return fail(std::string("stop: ") + std::string(hal::message(r.error())));
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!a.save.empty() && !last_frame.empty() &&
      !save_png(a.save, last_frame, config.width, config.height, config.format)) {
    return fail("cannot write " + a.save);
  }
  const auto& st = cam.stats();
  nlohmann::json dropped = nlohmann::json::object();
  for (const hal::DropReason r : hal::kAllDropReasons) {
    dropped[std::string(hal::name(r))] = st.frames.dropped_for(r);
  }
  const double interval = median(intervals_ms);
  nlohmann::json out = {
      {"device", options.device},
      {"simulated", a.simulate},
      {"width", config.width},
      {"height", config.height},
      {"format", hal::name(config.format)},
      {"frame_rate_hz", a.rate},
      {"received", st.frames.received.value()},
      {"completed", st.frames.completed.value()},
      {"dropped", dropped},
      {"conserved", st.frames.conserved()},
      {"missing_packets", st.missing_packets.value()},
      {"resend_requests", st.resend_requests.value()},
      {"resent_packets", st.resent_packets.value()},
      {"reconnects", st.reconnects.value()},
      {"median_frame_interval_ms", interval},
      {"seconds", seconds},
  };
  if (a.simulate) {
    out["packet_loss"] = a.loss;
    out["popped"] = popped;
    out["intact"] = intact;
  }
  if (back_to_first_frame_ms) {
    out["unplugged_ms"] = a.unplug_ms;
    out["first_frame_after_replug_ms"] = *back_to_first_frame_ms;
  }
  if (a.json) {
    std::cout << out.dump() << '\n';
  } else {
    std::cout << "device " << options.device << (a.simulate ? " (simulated)" : "") << ": "
              << config.width << "x" << config.height << " " << hal::name(config.format) << " at "
              << a.rate << " fps\n"
              << "frames: received " << st.frames.received.value() << ", completed "
              << st.frames.completed.value() << ", dropped " << st.frames.dropped_total();
    for (const hal::DropReason r : hal::kAllDropReasons) {
      if (st.frames.dropped_for(r) != 0) {
        std::cout << " (" << hal::name(r) << " " << st.frames.dropped_for(r) << ")";
      }
    }
    std::cout << (st.frames.conserved() ? "; all accounted for" : "; NOT all accounted for")
              << "\npackets: missing " << st.missing_packets.value() << ", resend requests "
              << st.resend_requests.value() << ", resent " << st.resent_packets.value()
              << "\nreconnects: " << st.reconnects.value() << "; median frame interval " << interval
              << " ms\n";
    if (a.simulate) {
      std::cout << (scene ? "picture: " : "pattern: ") << intact << " of " << popped
                << " delivered frames intact\n";
    }
    if (back_to_first_frame_ms) {
      std::cout << "unplugged for " << a.unplug_ms << " ms; first frame " << *back_to_first_frame_ms
                << " ms after the camera came back\n";
    }
  }
  const bool ok = st.frames.conserved() && (!a.simulate || intact == popped);
  return ok ? 0 : 1;
}

}  // namespace

Subcommand add_camera_command(CLI::App& lfr) {
  auto args = std::make_shared<CameraArgs>();
  CLI::App* app = lfr.add_subcommand(
      "camera",
      "Stream from a GigE Vision camera (or the simulated rig) and account for every frame");
  app->add_option("--device", args->device,
                  "Camera: IPv4 address, serial number or user-defined name; without "
                  "--interface anything Aravis opens (vendor-serial)");
  app->add_option("--interface", args->interface_address,
                  "This host's address on the camera's network: an address opens directly, a "
                  "serial or name is found by our GVCP discovery there");
  app->add_option("--discovery", args->discovery_address,
                  "Where --interface's discovery goes (default: that network's broadcast)");
  app->add_flag("--simulate", args->simulate,
                "Use the simulated camera (Aravis fake camera behind a lossy, resending relay)");
  app->add_option("--loss", args->loss, "Simulated GVSP packet loss, 0 to <1 (default 0)");
  app->add_option("--seed", args->seed, "Seed of the simulated loss (default 1)");
  app->add_option("--frames", args->frames, "Frames to account for (default 300)");
  app->add_option("--size", args->size, "WxH (default 640x480)");
  app->add_option("--format", args->format, "mono8, mono16, rgb8, bgr8, bayer_rg8 (default mono8)");
  app->add_option("--rate", args->rate, "Frames per second (default 30)");
  app->add_option("--buffers", args->buffers, "Frame buffers (default 8)");
  app->add_option("--unplug-after", args->unplug_after,
                  "With --simulate: unplug the camera after this many frames, then plug it back");
  app->add_option("--unplug-ms", args->unplug_ms, "How long it stays unplugged (default 1500)");
  app->add_option("--image", args->image,
                  "With --simulate: the simulated camera shows this picture (else a test pattern)");
  app->add_option("--save", args->save, "Write the last frame as a PNG");
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_camera(*args); }};
}

}  // namespace lfr::tools
