// lfr camera: stream from a GigE Vision camera, or from the simulated rig (the fake camera
// behind a lossy, resending network), and report what happened to every frame: completed,
// or dropped and why; packets missing and resent; reconnects; the frame rate. With
// --simulate every completed frame is also checked byte for byte against what the simulated
// camera was showing (the test pattern, or the picture given with --image), --unplug-after
// unplugs the simulated camera for a while to show the reconnect, and --save writes the last
// frame as a PNG.
#include <algorithm>
#include <array>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_options.hpp"
#include "cli_values.hpp"
#include "command.hpp"
#include "lfr/hal/core/debayer.hpp"
#include "lfr/hal/gige/gige_camera.hpp"
#include "lfr/hal/sim/still_image_scene.hpp"
#include "lfr/hal/sim/test_pattern.hpp"
#include "lfr/platform/build_config.hpp"
#include "median.hpp"
#include "progress_bar.hpp"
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
  ImageSize size{640, 480};
  hal::PixelFormat format = hal::PixelFormat::mono8;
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

// What a GigE camera can be asked for here (the others are the ToF camera's).
constexpr std::array kCameraFormats = {hal::PixelFormat::mono8, hal::PixelFormat::mono16,
                                       hal::PixelFormat::rgb8, hal::PixelFormat::bgr8,
                                       hal::PixelFormat::bayer_rg8};

int fail(const std::string& what) {
  std::cerr << "lfr camera: " << what << '\n';
  return 1;
}

// The combinations the parser cannot check by itself, or "".
std::string usage_error(const CameraArgs& a) {
  if (a.simulate == !a.device.empty()) {
    return "give either --device ADDRESS or --simulate";
  }
  if (!a.simulate && (a.loss != 0.0 || a.unplug_after != 0)) {
    return "--loss and --unplug-after need --simulate";
  }
  if (!a.image.empty() && !a.simulate) {
    return "--image needs --simulate";
  }
  return "";
}

// The simulated rig (--simulate): the fake camera, showing the test pattern or --image.
struct SimulatedRig {
  // Held where it stays: the simulated camera keeps its address.
  std::unique_ptr<hal::StillImageScene> scene;
#if LFR_WITH_ARAVIS
  hal::GigeSimulatorOptions options;
  std::unique_ptr<hal::GigeSimulator> camera;
#endif
};

// The rig, or why it cannot start.
expected<SimulatedRig, std::string> start_rig(const CameraArgs& a) {
  SimulatedRig rig;
  if (!a.image.empty()) {
    auto scene = load_scene(a.image);
    if (!scene) {
      return unexpected("cannot read the picture " + a.image);
    }
    rig.scene = std::make_unique<hal::StillImageScene>(std::move(*scene));
  }
  if (!a.simulate) {
    return rig;
  }
#if LFR_WITH_ARAVIS
  rig.options.packet_loss = a.loss;
  rig.options.seed = a.seed;
  if (rig.scene) {
    rig.options.scene = &hal::StillImageScene::fill;
    rig.options.scene_context = rig.scene.get();
  }
  auto s = hal::GigeSimulator::create(rig.options);
  if (!s) {
    return unexpected(std::string("cannot start the simulated camera on 127.0.0.1 / 127.0.0.2: ") +
                      std::string(hal::message(s.error())));
  }
  rig.camera = std::move(*s);
  return rig;
#else
  return unexpected(std::string(
      "the simulated GigE camera needs Aravis, which this build lacks (lfr --version)"));
#endif
}

// Unplugs the simulated camera for --unplug-ms and plugs it back (a new one in its place).
expected<void, std::string> unplug_and_replug(SimulatedRig& rig, const CameraArgs& a) {
#if LFR_WITH_ARAVIS
  rig.camera.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(a.unplug_ms));
  auto s = hal::GigeSimulator::create(rig.options);
  if (!s) {
    return unexpected(std::string("cannot restart the simulated camera"));
  }
  rig.camera = std::move(*s);
  return {};
#else
  (void)rig;
  (void)a;
  return unexpected(std::string("no simulated camera in this build"));
#endif
}

// The camera acquired, configured and streaming, or why not.
expected<void, std::string> start_camera(hal::GigeCamera& cam, const std::string& device,
                                         const hal::CameraConfig& config) {
  if (auto r = cam.acquire(); !r) {
    return unexpected(device + ": " + std::string(hal::message(r.error())));
  }
  if (auto r = cam.configure(config); !r) {
    return unexpected("configure: " + std::string(hal::message(r.error())));
  }
  if (auto r = cam.start(); !r) {
    return unexpected("start: " + std::string(hal::message(r.error())));
  }
  return {};
}

// What the stream delivered, beside the camera's own accounting.
struct Streamed {
  std::uint64_t popped = 0;
  std::uint64_t intact = 0;  // frames byte for byte what the simulated camera showed
  std::vector<double> intervals_ms;
  std::optional<double> back_to_first_frame_ms;  // after an unplug
  std::vector<std::byte> last_frame;             // with --save
  double seconds = 0.0;
};

// Pops frames until --frames were received (or three times their time has passed), checking
// each against the picture the simulated camera shows.
expected<Streamed, std::string> stream(hal::GigeCamera& cam, SimulatedRig& rig,
                                       const hal::CameraConfig& config, const CameraArgs& a) {
  // What every frame of the picture must be, byte for byte.
  std::vector<std::byte> expected_picture;
  if (rig.scene) {
    expected_picture.resize(std::size_t{config.width} * config.height *
                            hal::bytes_per_pixel(config.format));
    hal::StillImageScene::fill(rig.scene.get(), 0, expected_picture, config.width, config.height,
                               config.format);
  }
  Streamed out;
  ProgressBar progress("camera", "frames");
  std::optional<Timestamp> previous;
  bool unplugged = false;
  std::chrono::steady_clock::time_point plugged_back;
  const auto start = std::chrono::steady_clock::now();
  const auto limit =
      start + std::chrono::duration<double>(static_cast<double>(a.frames) / a.rate * 3.0 + 30.0);
  while (cam.stats().frames.received.value() < a.frames &&
         std::chrono::steady_clock::now() < limit) {
    if (a.simulate && !unplugged && a.unplug_after != 0 && out.popped >= a.unplug_after) {
      if (auto replugged = unplug_and_replug(rig, a); !replugged) {
        return unexpected(replugged.error());
      }
      unplugged = true;
      plugged_back = std::chrono::steady_clock::now();
      previous.reset();
    }
    auto f = cam.pop(std::chrono::milliseconds(200));
    if (!f) {
      continue;
    }
    ++out.popped;
    // The first frame the camera took after it came back (frames from before may still wait).
    if (unplugged && !out.back_to_first_frame_ms &&
        to_ns(f->info.host_time) > plugged_back.time_since_epoch().count()) {
      out.back_to_first_frame_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - plugged_back)
              .count();
    }
    if (previous) {
      out.intervals_ms.push_back(
          std::chrono::duration<double, std::milli>(f->info.host_time - *previous).count());
    }
    previous = f->info.host_time;
    const bool intact = rig.scene
                            ? std::equal(f->data.begin(), f->data.end(), expected_picture.begin(),
                                         expected_picture.end())
                            : a.simulate && hal::check_test_pattern(f->data, f->info.width,
                                                                    f->info.height, f->info.format)
                                                .has_value();
    out.intact += intact ? 1 : 0;
    if (!a.save.empty()) {
      out.last_frame.assign(f->data.begin(), f->data.end());
    }
    if (auto r = cam.release_frame(*f); !r) {
      return unexpected("release_frame: " + std::string(hal::message(r.error())));
    }
    progress.update(std::min(cam.stats().frames.received.value(), a.frames), a.frames);
  }
  progress.finish();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

nlohmann::json report_json(const hal::CameraStats& st, const Streamed& s,
                           const hal::CameraConfig& config, const std::string& device,
                           const CameraArgs& a) {
  nlohmann::json dropped = nlohmann::json::object();
  for (const hal::DropReason r : hal::kAllDropReasons) {
    dropped[std::string(hal::name(r))] = st.frames.dropped_for(r);
  }
  nlohmann::json out = {
      {"device", device},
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
      {"median_frame_interval_ms", median(s.intervals_ms)},
      {"seconds", s.seconds},
  };
  if (a.simulate) {
    out["packet_loss"] = a.loss;
    out["popped"] = s.popped;
    out["intact"] = s.intact;
  }
  if (s.back_to_first_frame_ms) {
    out["unplugged_ms"] = a.unplug_ms;
    out["first_frame_after_replug_ms"] = *s.back_to_first_frame_ms;
  }
  return out;
}

void report_text(const hal::CameraStats& st, const Streamed& s, const hal::CameraConfig& config,
                 const std::string& device, const CameraArgs& a) {
  std::cout << "device " << device << (a.simulate ? " (simulated)" : "") << ": " << config.width
            << "x" << config.height << " " << hal::name(config.format) << " at " << a.rate
            << " fps\n"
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
            << "\nreconnects: " << st.reconnects.value() << "; median frame interval "
            << median(s.intervals_ms) << " ms\n";
  if (a.simulate) {
    std::cout << (a.image.empty() ? "pattern: " : "picture: ") << s.intact << " of " << s.popped
              << " delivered frames intact\n";
  }
  if (s.back_to_first_frame_ms) {
    std::cout << "unplugged for " << a.unplug_ms << " ms; first frame " << *s.back_to_first_frame_ms
              << " ms after the camera came back\n";
  }
}

int run_camera(const CameraArgs& a) {
  if (const std::string usage = usage_error(a); !usage.empty()) {
    std::cerr << "lfr camera: " << usage << '\n';
    return 2;
  }
  auto rig = start_rig(a);
  if (!rig) {
    return fail(rig.error());
  }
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
  config.width = a.size.width;
  config.height = a.size.height;
  config.format = a.format;
  config.frame_rate_hz = a.rate;
  config.buffers = a.buffers;
  if (auto started = start_camera(cam, options.device, config); !started) {
    return fail(started.error());
  }
  auto streamed = stream(cam, *rig, config, a);
  if (!streamed) {
    return fail(streamed.error());
  }
  if (auto r = cam.stop(); !r) {
    return fail(std::string("stop: ") + std::string(hal::message(r.error())));
  }
  if (!a.save.empty() && !streamed->last_frame.empty() &&
      !save_png(a.save, streamed->last_frame, config.width, config.height, config.format)) {
    return fail("cannot write " + a.save);
  }
  const auto& st = cam.stats();
  if (a.json) {
    std::cout << report_json(st, *streamed, config, options.device, a).dump() << '\n';
  } else {
    report_text(st, *streamed, config, options.device, a);
  }
  const bool ok = st.frames.conserved() && (!a.simulate || streamed->intact == streamed->popped);
  return ok ? 0 : 1;
}

}  // namespace

Command add_camera_command(CLI::App& lfr) {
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
  app->add_option("--loss", args->loss, "Simulated GVSP packet loss, 0 to <1")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
  app->add_option("--seed", args->seed, "Seed of the simulated loss")->capture_default_str();
  app->add_option("--frames", args->frames, "Frames to account for")
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{100'000'000}))
      ->capture_default_str();
  add_size_option(*app, "--size", args->size, "Image size");
  add_enum_option(*app, "--format", args->format, "Pixel format",
                  std::span<const hal::PixelFormat>(kCameraFormats));
  app->add_option("--rate", args->rate, "Frames per second")
      ->check(CLI::Range(0.01, 10000.0))
      ->capture_default_str();
  app->add_option("--buffers", args->buffers, "Frame buffers")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}))
      ->capture_default_str();
  app->add_option("--unplug-after", args->unplug_after,
                  "With --simulate: unplug the camera after this many frames, then plug it back");
  app->add_option("--unplug-ms", args->unplug_ms, "How long it stays unplugged")
      ->capture_default_str();
  app->add_option("--image", args->image,
                  "With --simulate: the simulated camera shows this picture (else a test pattern)");
  app->add_option("--save", args->save, "Write the last frame as a PNG");
  app->add_flag("--json", args->json, "Print one JSON object");
  return {app, [args] { return run_camera(*args); }};
}

}  // namespace lfr::tools
