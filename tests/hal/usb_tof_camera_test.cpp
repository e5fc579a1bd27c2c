// The USB ToF backend through libusb against a device emulated by umockdev (these tests run
// under umockdev-wrapper): frames decoded, every fault dropped with its reason, the device
// unplugged in the middle of its transfers and plugged back. Each streaming test ends with the
// camera stopped and received == completed + sum(dropped).
#include "lfr/hal/tof/usb_tof_camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "lfr/hal/sim/emulated_tof_device.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::hal::CameraConfig;
using lfr::hal::DropReason;
using lfr::hal::Error;
using lfr::hal::UsbTofCamera;

constexpr std::uint16_t kW = 64;
constexpr std::uint16_t kH = 48;

std::unique_ptr<UsbTofCamera> camera() {
  lfr::hal::UsbTofOptions o;
  o.decoder.width = kW;
  o.decoder.height = kH;
  o.decoder.intrinsics = {55.0f, 55.0f, 31.5f, 23.5f};
  o.transfer_timeout = 200ms;
  return UsbTofCamera::create(o).value();
}

CameraConfig depth_config() {
  CameraConfig c;
  c.width = kW;
  c.height = kH;
  c.format = lfr::hal::PixelFormat::depth_m32f;
  c.buffers = 4;
  return c;
}

// Pops until the camera has seen `frames`; returns how many arrived, checking each is the
// simulated plane (z about 1.2 m at the centre).
std::uint64_t stream(UsbTofCamera& cam, std::uint64_t frames, std::chrono::seconds limit) {
  std::uint64_t popped = 0;
  const auto until = std::chrono::steady_clock::now() + limit;
  while (cam.stats().frames.received.value() < frames && std::chrono::steady_clock::now() < until) {
    auto f = cam.pop(100ms);
    if (!f) {
      continue;
    }
    ++popped;
    const auto images = cam.images(*f);
    const float centre = images.depth_m[std::size_t{kH / 2} * kW + kW / 2];
    EXPECT_NEAR(centre, 1.2f, 0.08f);
    EXPECT_EQ(images.amplitude.size(), std::size_t{kW} * kH);
    EXPECT_TRUE(cam.release_frame(*f));
  }
  return popped;
}

void expect_conserved(const UsbTofCamera& cam) {
  const auto& s = cam.stats().frames;
  for (const DropReason r : lfr::hal::kAllDropReasons) {
    if (s.dropped_for(r) != 0) {
      std::printf("dropped %s: %llu\n", std::string(name(r)).c_str(),
                  static_cast<unsigned long long>(s.dropped_for(r)));
    }
  }
  EXPECT_TRUE(s.conserved()) << "received " << s.received.value() << " completed "
                             << s.completed.value() << " dropped " << s.dropped_total();
}

TEST(UsbTofCamera, AbsentDeviceIsNotFound) {
  auto cam = camera();  // no emulated device in this test
  EXPECT_EQ(cam->acquire().error(), Error::device_not_found);
}

TEST(UsbTofCamera, StreamsDecodedFramesAndRefusesWrongConfigurations) {
  auto device = lfr::hal::EmulatedTofDevice::create(kW, kH).value();
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  CameraConfig wrong = depth_config();
  wrong.width = 320;
  EXPECT_EQ(cam->configure(wrong).error(), Error::invalid_configuration);
  wrong = depth_config();
  wrong.format = lfr::hal::PixelFormat::mono8;
  EXPECT_EQ(cam->configure(wrong).error(), Error::unsupported_format);
  ASSERT_TRUE(cam->configure(depth_config()));
  ASSERT_TRUE(cam->start());
  EXPECT_GE(stream(*cam, 100, 30s), 95u);
  EXPECT_FALSE(device.trigger(1)) << "a free-running device takes no edges";
  ASSERT_TRUE(cam->stop());
  EXPECT_EQ(cam->stats().frames.dropped_total(), 0u);
  expect_conserved(*cam);
  ASSERT_TRUE(cam->release());
}

// A scene whose distance follows the trigger: 1 m + 10 cm per edge id, everywhere.
void ramp_scene(void* /*context*/, std::uint32_t trigger_id, std::span<float> distance_m,
                std::span<float> reflectance) {
  std::fill(distance_m.begin(), distance_m.end(), 1.0f + 0.1f * static_cast<float>(trigger_id));
  std::fill(reflectance.begin(), reflectance.end(), 0.8f);
}

// Triggered, the device sends one frame per edge and nothing between them; each frame
// carries its edge's id and shows what the scene put in front of the sensor for that edge.
// Edges beyond what it holds are refused, not queued without bound.
TEST(UsbTofCamera, ATriggeredDeviceSendsOneFramePerEdgeWithItsIdAndItsScene) {
  lfr::hal::EmulatedTofOptions o;
  o.triggered = true;
  o.scene = &ramp_scene;
  auto device = lfr::hal::EmulatedTofDevice::create(kW, kH, o).value();
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(depth_config()));
  ASSERT_TRUE(cam->start());
  EXPECT_FALSE(cam->pop(300ms)) << "a frame without an edge";
  for (std::uint32_t id = 1; id <= 8; ++id) {
    ASSERT_TRUE(device.trigger(id));
    auto f = cam->pop(10s);
    ASSERT_TRUE(f) << "no frame for edge " << id;
    EXPECT_EQ(f->info.trigger_id, id);
    const auto images = cam->images(*f);
    const float centre = images.depth_m[std::size_t{kH / 2} * kW + kW / 2];
    EXPECT_NEAR(centre, 1.0f + 0.1f * static_cast<float>(id), 0.08f) << "edge " << id;
    ASSERT_TRUE(cam->release_frame(*f));
  }
  ASSERT_TRUE(cam->stop());
  EXPECT_EQ(cam->stats().frames.received.value(), 8u);
  EXPECT_EQ(device.frames_sent(), 8u);
  expect_conserved(*cam);
  // Stopped, nobody takes the frames: the device holds kPendingEdges edges, then refuses.
  for (std::size_t i = 0; i < lfr::hal::EmulatedTofDevice::kPendingEdges; ++i) {
    EXPECT_TRUE(device.trigger(static_cast<std::uint32_t>(100 + i)));
  }
  EXPECT_FALSE(device.trigger(200));
  ASSERT_TRUE(cam->release());
}

void near_scene(void* /*context*/, std::uint32_t /*trigger_id*/, std::span<float> distance_m,
                std::span<float> reflectance) {
  std::fill(distance_m.begin(), distance_m.end(), 0.3f);
  std::fill(reflectance.begin(), reflectance.end(), 0.9f);
}

// A bright surface at 0.3 m saturates the samples at the model's exposure (every pixel
// invalid); with auto-exposure the device shortens the exposure and the depth is measured.
TEST(UsbTofCamera, AutoExposureKeepsANearSurfaceFromSaturating) {
  for (const bool auto_exposure : {false, true}) {
    lfr::hal::EmulatedTofOptions o;
    o.triggered = true;
    o.scene = &near_scene;
    o.auto_exposure = auto_exposure;
    auto device = lfr::hal::EmulatedTofDevice::create(kW, kH, o).value();
    auto cam = camera();
    ASSERT_TRUE(cam->acquire());
    ASSERT_TRUE(cam->configure(depth_config()));
    ASSERT_TRUE(cam->start());
    ASSERT_TRUE(device.trigger(1));
    auto f = cam->pop(10s);
    ASSERT_TRUE(f);
    const float centre = cam->images(*f).depth_m[std::size_t{kH / 2} * kW + kW / 2];
    if (auto_exposure) {
      EXPECT_NEAR(centre, 0.3f, 0.03f);
    } else {
      EXPECT_EQ(centre, 0.0f) << "saturated: no depth";
    }
    ASSERT_TRUE(cam->release_frame(*f));
    ASSERT_TRUE(cam->stop());
    ASSERT_TRUE(cam->release());
  }
}

// Fault test: truncated frame, bad CRC, wrong magic, a sequence gap.
TEST(UsbTofCamera, EveryMalformedFrameIsDroppedWithItsReason) {
  auto device = lfr::hal::EmulatedTofDevice::create(kW, kH).value();
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(depth_config()));
  ASSERT_TRUE(cam->start());
  EXPECT_GE(stream(*cam, 10, 30s), 1u);
  device.truncate_next();
  EXPECT_GE(stream(*cam, 20, 30s), 1u);
  device.corrupt_next();
  EXPECT_GE(stream(*cam, 30, 30s), 1u);
  device.wrong_magic_next();
  EXPECT_GE(stream(*cam, 40, 30s), 1u);
  device.skip_sequences(3);
  EXPECT_GE(stream(*cam, 60, 30s), 1u);
  ASSERT_TRUE(cam->stop());
  const auto& s = cam->stats().frames;
  EXPECT_EQ(s.dropped_for(DropReason::incomplete_transfer), 1u);  // truncated
  EXPECT_EQ(s.dropped_for(DropReason::bad_checksum), 1u);
  EXPECT_EQ(s.dropped_for(DropReason::protocol_error), 1u);  // wrong magic
  EXPECT_EQ(s.dropped_for(DropReason::sequence_gap), 3u);
  expect_conserved(*cam);
}

// Fault test: the device unplugged while transfers are in flight, then plugged back.
TEST(UsbTofCamera, ResumesAfterTheDeviceIsUnpluggedMidTransferAndPluggedBack) {
  auto device = lfr::hal::EmulatedTofDevice::create(kW, kH).value();
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(depth_config()));
  ASSERT_TRUE(cam->start());
  EXPECT_GT(stream(*cam, 30, 30s), 20u);
  device.unplug();
  std::this_thread::sleep_for(300ms);
  while (auto f = cam->pop(0ms)) {
    ASSERT_TRUE(cam->release_frame(*f));
  }
  EXPECT_FALSE(cam->pop(100ms)) << "frames from an unplugged device";
  const auto sent_before = device.frames_sent();
  device.plug();
  const auto received = cam->stats().frames.received.value();
  EXPECT_GT(stream(*cam, received + 30, 30s), 20u) << "no frames after plugging back";
  EXPECT_GT(device.frames_sent(), sent_before);
  ASSERT_TRUE(cam->stop());
  EXPECT_EQ(cam->stats().reconnects.value(), 1u);
  expect_conserved(*cam);
}

// The event thread (libusb's event handling, parsing, decoding, accounting, delivery) seen
// from a callback, which runs on it: its allocations between the 10th frame and the 100th.
// Ours are none (the stream's path is checked allocation-free in lfr_alloc_guard_tests);
// libusb 1.0.26's Linux backend callocs the URB list on every libusb_submit_transfer, so
// resubmitting a frame's transfer costs exactly one allocation, which this measures.
struct AllocationSink {
  UsbTofCamera* camera = nullptr;
  std::atomic<int> frames{0};
  std::atomic<int> refused{0};  // frames release_frame() did not take back
  std::uint64_t at_10 = 0;
  std::atomic<std::uint64_t> from_10_to_100{0};
  static void on_frame(void* context, const lfr::hal::Frame& f) {
    auto& self = *static_cast<AllocationSink*>(context);
    if (!self.camera->release_frame(f)) {
      self.refused.fetch_add(1);
    }
    const int n = self.frames.fetch_add(1) + 1;
    if (n == 10) {
      self.at_10 = lfr::testing::thread_allocation_counts().allocations;
    } else if (n == 100) {
      self.from_10_to_100.store(lfr::testing::thread_allocation_counts().allocations - self.at_10);
    }
  }
};

TEST(UsbTofCamera, TheEventThreadAllocatesOnlyLibusbsUrbListPerFrame) {
  auto device = lfr::hal::EmulatedTofDevice::create(kW, kH).value();
  auto cam = camera();
  AllocationSink sink;
  sink.camera = cam.get();
  CameraConfig c = depth_config();
  c.on_frame = &AllocationSink::on_frame;
  c.on_frame_context = &sink;
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(c));
  ASSERT_TRUE(cam->start());
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (sink.frames.load() < 100 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_TRUE(cam->stop());
  ASSERT_GE(sink.frames.load(), 100);
  std::printf("USB event thread: %llu allocations over 90 frames\n",
              static_cast<unsigned long long>(sink.from_10_to_100.load()));
  EXPECT_LE(sink.from_10_to_100.load(), 90u) << "more than libusb's one a resubmission";
  EXPECT_EQ(sink.refused.load(), 0);
  expect_conserved(*cam);
}

TEST(UsbTofCamera, CallsOutOfOrderAreRefused) {
  auto device = lfr::hal::EmulatedTofDevice::create(kW, kH).value();
  auto cam = camera();
  EXPECT_EQ(cam->start().error(), Error::wrong_state);
  ASSERT_TRUE(cam->acquire());
  EXPECT_EQ(cam->pop(1ms).error(), Error::wrong_state);
  ASSERT_TRUE(cam->configure(depth_config()));
  ASSERT_TRUE(cam->start());
  EXPECT_EQ(cam->release().error(), Error::wrong_state);
  ASSERT_TRUE(cam->stop());
  EXPECT_EQ(cam->stop().error(), Error::wrong_state);
  ASSERT_TRUE(cam->release());
  expect_conserved(*cam);
}

}  // namespace
