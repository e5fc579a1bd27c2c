// The GigE Vision backend against the simulated camera over loopback: the real GVCP/GVSP
// protocols between Aravis's fake camera (behind the simulator's lossy, resending relay) and
// the backend. Every streaming test ends with the camera stopped and the accounting checked:
// received == completed + sum(dropped), and every completed frame's bytes are the pattern.
#include "lfr/hal/gige_camera.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "lfr/hal/gige_simulator.hpp"
#include "lfr/hal/test_pattern.hpp"
#include "lfr/testing/allocation_guard.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::hal::CameraConfig;
using lfr::hal::CameraState;
using lfr::hal::DropReason;
using lfr::hal::Error;
using lfr::hal::GigeCamera;
using lfr::hal::GigeSimulator;
using lfr::hal::PixelFormat;

std::unique_ptr<GigeSimulator> simulator(double loss = 0.0, std::uint64_t seed = 1) {
  lfr::hal::GigeSimulatorOptions o;
  o.packet_loss = loss;
  o.seed = seed;
  auto sim = GigeSimulator::create(o);
  EXPECT_TRUE(sim) << "simulated camera on 127.0.0.1 / 127.0.0.2: "
                   << (sim ? "" : message(sim.error()));
  return sim ? std::move(*sim) : nullptr;
}

std::unique_ptr<GigeCamera> camera() {
  lfr::hal::GigeCameraOptions o;
  o.device = "127.0.0.2";
  o.interface_address = "127.0.0.1";
  return GigeCamera::create(o).value();
}

CameraConfig vga(PixelFormat format = PixelFormat::mono8) {
  CameraConfig c;
  c.width = 640;
  c.height = 480;
  c.format = format;
  c.frame_rate_hz = 30.0;
  c.buffers = 8;
  c.sensor_id = 3;
  return c;
}

struct Streamed {
  std::uint64_t popped = 0;
  std::uint64_t intact = 0;  // the pattern, byte for byte
};

// Pops and checks frames until the camera has seen `frames` (completed or dropped).
Streamed stream(GigeCamera& cam, std::uint64_t frames, std::chrono::seconds limit) {
  Streamed s;
  const auto until = std::chrono::steady_clock::now() + limit;
  while (cam.stats().frames.received.value() < frames && std::chrono::steady_clock::now() < until) {
    auto f = cam.pop(200ms);
    if (!f) {
      continue;
    }
    ++s.popped;
    const auto& i = f->info;
    if (lfr::hal::check_test_pattern(f->data, i.width, i.height, i.format)) {
      ++s.intact;
    }
    EXPECT_TRUE(cam.release_frame(*f));
  }
  return s;
}

// The camera unplugged for `gone` and plugged back (a new simulator); then `more` frames
// past those received so far.
Streamed replug_and_stream(std::unique_ptr<GigeSimulator>& sim, GigeCamera& cam,
                           std::chrono::milliseconds gone, std::uint64_t more) {
  sim.reset();
  std::this_thread::sleep_for(gone);
  sim = simulator();
  if (!sim) {
    return {};
  }
  return stream(cam, cam.stats().frames.received.value() + more, 10s);
}

void print_stats(const char* what, const lfr::hal::CameraStats& s) {
  std::printf("%s: received %llu completed %llu", what,
              static_cast<unsigned long long>(s.frames.received.value()),
              static_cast<unsigned long long>(s.frames.completed.value()));
  for (const DropReason r : lfr::hal::kAllDropReasons) {
    if (s.frames.dropped_for(r) != 0) {
      std::printf(" %s %llu", std::string(name(r)).c_str(),
                  static_cast<unsigned long long>(s.frames.dropped_for(r)));
    }
  }
  std::printf(" | missing packets %llu resend requests %llu resent %llu reconnects %llu\n",
              static_cast<unsigned long long>(s.missing_packets.value()),
              static_cast<unsigned long long>(s.resend_requests.value()),
              static_cast<unsigned long long>(s.resent_packets.value()),
              static_cast<unsigned long long>(s.reconnects.value()));
}

TEST(GigeCamera, CallsOutOfOrderAreRefused) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  EXPECT_EQ(cam->state(), CameraState::available);
  EXPECT_EQ(cam->configure(vga()).error(), Error::wrong_state);
  EXPECT_EQ(cam->start().error(), Error::wrong_state);
  EXPECT_EQ(cam->pop(1ms).error(), Error::wrong_state);
  ASSERT_TRUE(cam->acquire());
  EXPECT_EQ(cam->acquire().error(), Error::wrong_state);
  EXPECT_EQ(cam->start().error(), Error::wrong_state);
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->configure(vga()));  // reconfiguring is allowed
  ASSERT_TRUE(cam->start());
  EXPECT_EQ(cam->state(), CameraState::streaming);
  EXPECT_EQ(cam->configure(vga()).error(), Error::wrong_state);
  EXPECT_EQ(cam->release().error(), Error::wrong_state);
  lfr::hal::Frame bogus;
  bogus.slot = 99;
  EXPECT_EQ(cam->release_frame(bogus).error(), Error::wrong_state);
  ASSERT_TRUE(cam->stop());
  EXPECT_EQ(cam->stop().error(), Error::wrong_state);
  ASSERT_TRUE(cam->release());
  EXPECT_EQ(cam->state(), CameraState::available);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

TEST(GigeCamera, ConfigurationsTheDeviceCannotTakeAreRefused) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  EXPECT_EQ(cam->configure(vga(PixelFormat::depth_m32f)).error(), Error::unsupported_format);
  EXPECT_EQ(cam->configure(vga(PixelFormat::bgr8)).error(), Error::unsupported_format);
  CameraConfig still = vga();
  still.frame_rate_hz = 0.0;
  EXPECT_EQ(cam->configure(still).error(), Error::invalid_configuration);
  CameraConfig none = vga();
  none.buffers = 0;
  EXPECT_EQ(cam->configure(none).error(), Error::invalid_configuration);
  EXPECT_EQ(cam->state(), CameraState::acquired);
  ASSERT_TRUE(cam->configure(vga(PixelFormat::rgb8)));
}

TEST(GigeCamera, AnAbsentDeviceIsNotFound) {
  lfr::hal::GigeCameraOptions o;
  o.device = "127.0.0.3";  // nothing listens there
  o.interface_address = "127.0.0.1";
  auto cam = GigeCamera::create(o).value();
  EXPECT_EQ(cam->acquire().error(), Error::device_not_found);
  EXPECT_EQ(cam->state(), CameraState::available);
  o.device = "no such serial";  // not an address: looked for by discovery
  o.discovery_address = "127.0.0.3";
  EXPECT_EQ(GigeCamera::create(o).value()->acquire().error(), Error::device_not_found);
}

// Opened by serial number: our GVCP discovery (unicast to the rig's address, since loopback
// has no broadcast) finds the simulated camera, which then streams as when opened by address.
TEST(GigeCamera, OpensByTheSerialNumberItsDiscoveryAnswerCarries) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  lfr::hal::GigeCameraOptions o;
  o.device = "LFR-SIM-7";
  o.interface_address = "127.0.0.1";
  o.discovery_address = "127.0.0.2";
  EXPECT_EQ(GigeCamera::create(o).value()->acquire().error(), Error::device_not_found);
  o.device = "LFR-SIM-0";
  auto cam = GigeCamera::create(o).value();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  const Streamed s = stream(*cam, 10, 10s);
  EXPECT_EQ(s.popped, 10u);
  EXPECT_EQ(s.intact, s.popped);
  // Unplugged and back: found again by discovery, not at the address it had.
  const Streamed after = replug_and_stream(sim, *cam, 1s, 10);
  ASSERT_TRUE(sim);
  EXPECT_GE(after.popped, 5u) << "no frames after the camera came back";
  EXPECT_EQ(after.intact, after.popped);
  ASSERT_TRUE(cam->stop());
  EXPECT_GE(cam->stats().reconnects.value(), 1u);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

TEST(GigeCamera, RgbFramesArriveIntactAndDescribed) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga(PixelFormat::rgb8)));
  ASSERT_TRUE(cam->start());
  auto f = cam->pop(3s);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->info.format, PixelFormat::rgb8);
  EXPECT_EQ(f->info.width, 640u);
  EXPECT_EQ(f->info.stride, 640u * 3);
  EXPECT_EQ(f->info.sensor_id, 3u);
  EXPECT_EQ(f->data.size(), 640u * 480 * 3);
  EXPECT_NE(f->info.device_time_ns, 0u);
  EXPECT_TRUE(lfr::hal::check_test_pattern(f->data, 640, 480, PixelFormat::rgb8));
  ASSERT_TRUE(cam->release_frame(*f));
  ASSERT_TRUE(cam->stop());
  EXPECT_TRUE(cam->stats().frames.conserved());
}

// 300 frames of 640x480 at 30 fps through 0 %, 1 % and 5 % packet loss, with resend.
class GigePacketLoss : public ::testing::TestWithParam<double> {};

TEST_P(GigePacketLoss, EveryFrameIsCompletedIntactOrDroppedWithAReason) {
  const double loss = GetParam();
  auto sim = simulator(loss, 7);
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  const Streamed s = stream(*cam, 300, 40s);
  ASSERT_TRUE(cam->stop());
  const auto& st = cam->stats();
  print_stats(loss == 0.0 ? "0 % loss" : loss < 0.02 ? "1 % loss" : "5 % loss", st);
  const auto net = sim->stats();
  std::printf(
      "  network: packets %llu lost %llu resend requests %llu resent %llu unavailable %llu\n",
      static_cast<unsigned long long>(net.packets),
      static_cast<unsigned long long>(net.packets_lost),
      static_cast<unsigned long long>(net.resend_requests),
      static_cast<unsigned long long>(net.packets_resent),
      static_cast<unsigned long long>(net.packets_unavailable));
  EXPECT_GE(st.frames.received.value(), 300u);
  EXPECT_TRUE(st.frames.conserved());
  // Completed frames reach pop(), but for those still queued when the stream stopped.
  EXPECT_LE(s.popped, st.frames.completed.value());
  EXPECT_GE(s.popped + vga().buffers, st.frames.completed.value());
  EXPECT_EQ(s.intact, s.popped) << "a completed frame with a wrong byte";
  if (loss == 0.0) {
    EXPECT_EQ(st.frames.dropped_total(), 0u);
    EXPECT_EQ(st.missing_packets.value(), 0u);
  } else {
    EXPECT_GT(net.packets_lost, 0u);
    EXPECT_GT(st.resend_requests.value(), 0u);
    EXPECT_GT(st.resent_packets.value(), 0u);
    // Resend must recover most frames that lost packets (without it, 1 % loss of ~220
    // packets a frame leaves 11 % of frames whole, and 5 % none).
    EXPECT_GE(st.frames.completed.value() * 10, st.frames.received.value() * 9);
  }
}

INSTANTIATE_TEST_SUITE_P(Loss, GigePacketLoss, ::testing::Values(0.0, 0.01, 0.05));

TEST(GigeCamera, ReconnectsWithinTwoSecondsOfTheCameraComingBack) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  const Streamed before = stream(*cam, 30, 10s);
  EXPECT_EQ(before.intact, before.popped);
  sim.reset();  // unplugged
  std::this_thread::sleep_for(1500ms);
  while (auto f = cam->pop(0ms)) {  // frames completed before it went
    ASSERT_TRUE(cam->release_frame(*f));
  }
  EXPECT_FALSE(cam->pop(300ms)) << "frames after the camera went away";
  sim = simulator();  // plugged back
  ASSERT_TRUE(sim);
  const auto back = std::chrono::steady_clock::now();
  auto f = cam->pop(5s);
  const auto took = std::chrono::steady_clock::now() - back;
  ASSERT_TRUE(f) << "no frame after the camera came back";
  EXPECT_TRUE(lfr::hal::check_test_pattern(f->data, 640, 480, PixelFormat::mono8));
  ASSERT_TRUE(cam->release_frame(*f));
  std::printf("reconnect: first frame %.0f ms after the camera came back\n",
              std::chrono::duration<double, std::milli>(took).count());
  EXPECT_LE(took, 2s);
  const auto received = cam->stats().frames.received.value();
  const Streamed after = stream(*cam, received + 30, 10s);
  EXPECT_EQ(after.intact, after.popped);
  ASSERT_TRUE(cam->stop());
  print_stats("reconnect", cam->stats());
  // One reconnect; under ThreadSanitizer's slowdown the first frame after it sometimes comes
  // so late that the liveness probe, queued behind Aravis's own requests, misses too, and the
  // backend opens the camera a second time (seen in about one run in four there, never in a
  // plain build).
  EXPECT_GE(cam->stats().reconnects.value(), 1u);
  EXPECT_LE(cam->stats().reconnects.value(), 2u);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

// A camera that restarts faster than the backend notices it went (here 200 ms) answers every
// probe but no longer streams to us: the stream is opened again all the same.
TEST(GigeCamera, ACameraThatRestartsQuicklyIsOpenedAgain) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  (void)stream(*cam, 20, 10s);
  const Streamed after = replug_and_stream(sim, *cam, 200ms, 20);
  ASSERT_TRUE(sim);
  EXPECT_GE(after.popped, 15u) << "no frames after a quick restart";
  EXPECT_EQ(after.intact, after.popped);
  ASSERT_TRUE(cam->stop());
  print_stats("quick restart", cam->stats());
  EXPECT_GE(cam->stats().reconnects.value(), 1u);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

TEST(GigeCamera, AConsumerHoldingEveryBufferCostsFramesAsPoolExhausted) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  CameraConfig c = vga();
  c.buffers = 3;
  ASSERT_TRUE(cam->configure(c));
  ASSERT_TRUE(cam->start());
  std::vector<lfr::hal::Frame> held;
  while (held.size() < 3) {
    auto f = cam->pop(3s);
    ASSERT_TRUE(f);
    held.push_back(*f);
  }
  std::this_thread::sleep_for(500ms);  // ~15 frames with nowhere to go
  for (const auto& f : held) {
    ASSERT_TRUE(cam->release_frame(f));
  }
  const auto received = cam->stats().frames.received.value();
  const Streamed s = stream(*cam, received + 10, 10s);
  EXPECT_EQ(s.intact, s.popped);
  ASSERT_TRUE(cam->stop());
  print_stats("held buffers", cam->stats());
  EXPECT_GE(cam->stats().frames.dropped_for(DropReason::pool_exhausted), 5u);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

// Frames through a callback, which runs on the backend's receiver thread (ours: Aravis's pop,
// the accounting, delivery): every frame intact, and that thread's allocation count between
// the 10th frame and the 100th.
struct CallbackSink {
  GigeCamera* camera = nullptr;
  std::atomic<int> frames{0};
  std::atomic<int> intact{0};
  std::uint64_t at_10 = 0;
  std::atomic<std::uint64_t> from_10_to_100{0};
  static void on_frame(void* context, const lfr::hal::Frame& f) {
    auto& self = *static_cast<CallbackSink*>(context);
    if (lfr::hal::check_test_pattern(f.data, f.info.width, f.info.height, f.info.format)) {
      self.intact.fetch_add(1);
    }
    (void)self.camera->release_frame(f);
    const int n = self.frames.fetch_add(1) + 1;
    if (n == 10) {
      self.at_10 = lfr::testing::thread_allocation_counts().allocations;
    } else if (n == 100) {
      self.from_10_to_100.store(lfr::testing::thread_allocation_counts().allocations - self.at_10);
    }
  }
};

TEST(GigeCamera, FramesCanGoToACallbackWhoseThreadAllocatesNothing) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  CallbackSink sink;
  sink.camera = cam.get();
  CameraConfig c = vga();
  c.on_frame = &CallbackSink::on_frame;
  c.on_frame_context = &sink;
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(c));
  ASSERT_TRUE(cam->start());
  EXPECT_EQ(cam->pop(1ms).error(), Error::wrong_state);
  const auto until = std::chrono::steady_clock::now() + 20s;
  while (sink.frames.load() < 100 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(cam->stop());
  ASSERT_GE(sink.frames.load(), 100);
  EXPECT_EQ(sink.intact.load(), sink.frames.load());
  EXPECT_EQ(cam->stats().frames.completed.value(), static_cast<std::uint64_t>(sink.frames.load()));
  std::printf("receiver thread: %llu allocations over 90 frames\n",
              static_cast<unsigned long long>(sink.from_10_to_100.load()));
  EXPECT_EQ(sink.from_10_to_100.load(), 0u);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

// Measured, not asserted to be zero: Aravis and GLib allocate inside their own threads and
// in arv_stream_push_buffer (a GQueue node per buffer). The figures go to the README.
TEST(GigeCamera, AllocationsWhileStreamingAreMeasured) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  (void)stream(*cam, 10, 10s);  // warm up
  const auto start = cam->stats().frames.received.value();
  const lfr::testing::AllocationGuard guard;
  const Streamed s = stream(*cam, start + 90, 20s);
  const auto process = guard.allocations();
  const auto consumer = guard.this_thread_allocations();
  ASSERT_TRUE(cam->stop());
  ASSERT_GT(s.popped, 0u);
  std::printf(
      "allocations while streaming %llu frames: %.1f per frame in the process (Aravis, "
      "GLib, the simulator), %.2f per frame on the consumer's thread\n",
      static_cast<unsigned long long>(s.popped), double(process) / double(s.popped),
      double(consumer) / double(s.popped));
  RecordProperty("allocations_per_frame_process",
                 std::to_string(double(process) / double(s.popped)));
  // pop() and our half of release_frame() allocate nothing; Aravis's push of the buffer
  // back takes a GQueue node from GLib's slice allocator, which now and then refills its
  // per-thread magazine with malloc: at most one per frame.
  EXPECT_LE(consumer, s.popped);
  RecordProperty("allocations_per_frame_consumer",
                 std::to_string(double(consumer) / double(s.popped)));
  EXPECT_TRUE(cam->stats().frames.conserved());
}

}  // namespace
