// The GigE Vision backend against the simulated camera over loopback: the real GVCP/GVSP
// protocols between Aravis's fake camera (behind the simulator's lossy, resending relay) and
// the backend. Every streaming test ends with the camera stopped and the accounting checked:
// received == completed + sum(dropped), and every completed frame's bytes are the pattern.
#include "lfr/hal/gige/gige_camera.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "lfr/hal/sim/gige_simulator.hpp"
#include "lfr/hal/sim/test_pattern.hpp"
#include "lfr/platform/steady_clock.hpp"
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

std::unique_ptr<GigeCamera> camera(bool packet_socket = true) {
  lfr::hal::GigeCameraOptions o;
  o.device = "127.0.0.2";
  o.interface_address = "127.0.0.1";
  o.packet_socket = packet_socket;
  return GigeCamera::create(o).value();
}

// How Aravis receives with packet_socket = true here: a packet socket needs CAP_NET_RAW.
const char* stream_method(bool packet_socket) {
  if (!packet_socket) {
    return "standard socket";
  }
  const int fd = ::socket(AF_PACKET, SOCK_RAW, 0);
  if (fd < 0) {
    return "standard socket (no CAP_NET_RAW for a packet socket)";
  }
  ::close(fd);
  return "packet socket";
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
  return stream(cam, cam.stats().frames.received.value() + more, 30s);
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
  const Streamed s = stream(*cam, 10, 30s);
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

// GVSP has no trigger id: the strobes recorded for the camera's line stamp its frames, each
// strobe once, the oldest one within the window before the frame, stale ones passed over.
TEST(GigeCamera, FramesTakeTheTriggerIdOfTheStrobeBeforeThem) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  const lfr::SteadyClock clock;
  auto strobes = lfr::hal::StrobeStamps::create(30s).value();  // a loaded machine starts slowly
  lfr::hal::GigeCameraOptions o;
  o.device = "127.0.0.2";
  o.interface_address = "127.0.0.1";
  o.clock = &clock;
  o.strobes = strobes.get();
  auto cam = GigeCamera::create(o).value();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  // Recorded before the stream starts (the receiver thread, started later, sees them).
  ASSERT_TRUE(strobes->record({0, 1, clock.now() - 60s, 41}));  // its frame never came
  ASSERT_TRUE(strobes->record({0, 2, clock.now(), 42}));
  ASSERT_TRUE(cam->start());
  auto first = cam->pop(5s);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->info.trigger_id, 42u);
  ASSERT_TRUE(cam->release_frame(*first));
  auto second = cam->pop(5s);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->info.trigger_id, 0u);  // no strobe of its own: free-running
  ASSERT_TRUE(cam->release_frame(*second));
  ASSERT_TRUE(cam->stop());
  const auto& s = strobes->stats();
  EXPECT_EQ(s.recorded.value(), 2u);
  EXPECT_EQ(s.unclaimed.value(), 1u);
  EXPECT_EQ(s.stamped.value(), 1u);
  EXPECT_EQ(s.unstamped.value(), cam->stats().frames.received.value() - 1);
}

// Triggered on its line (TriggerMode::hardware), the camera exposes once per edge and never
// by itself: before the rate was set ahead of the trigger, Aravis's set_frame_rate cleared
// the trigger and the camera ran free. Each edge waits for its frame, so the count is exact
// on a loaded machine; an edge the camera has not taken yet is refused, not queued.
TEST(GigeCamera, ATriggeredCameraExposesOncePerEdgeOnItsLine) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  EXPECT_FALSE(sim->pulse()) << "an edge before any host set the camera up to take it";
  lfr::hal::GigeCameraOptions o;
  o.device = "127.0.0.2";
  o.interface_address = "127.0.0.1";
  o.trigger_line = "Line0";  // the fake camera's input, where the simulator drives edges
  auto cam = GigeCamera::create(o).value();
  ASSERT_TRUE(cam->acquire());
  CameraConfig c = vga();
  c.trigger = lfr::hal::TriggerMode::hardware;
  ASSERT_TRUE(cam->configure(c));
  ASSERT_TRUE(cam->start());
  EXPECT_FALSE(cam->pop(500ms)) << "a frame without an edge: the camera runs free";
  constexpr int kEdges = 12;
  for (int i = 0; i < kEdges; ++i) {
    // The stream may still be setting up when the first edge comes: that edge is taken
    // once the camera streams (the fake camera holds it until it exposes).
    ASSERT_TRUE(sim->pulse()) << "edge " << i;
    auto f = cam->pop(10s);
    ASSERT_TRUE(f) << "no frame for edge " << i;
    EXPECT_TRUE(lfr::hal::check_test_pattern(f->data, 640, 480, PixelFormat::mono8));
    ASSERT_TRUE(cam->release_frame(*f));
  }
  EXPECT_FALSE(cam->pop(300ms)) << "more frames than edges";
  ASSERT_TRUE(cam->stop());
  EXPECT_EQ(cam->stats().frames.received.value(), std::uint64_t{kEdges});
  EXPECT_EQ(sim->stats().frames, std::uint64_t{kEdges});
  EXPECT_TRUE(cam->stats().frames.conserved());
}

// 150 frames of 640x480 at 30 fps through 0 %, 1 % and 5 % packet loss, with resend, by
// each of Aravis's ways of receiving (a packet socket where permitted, a standard socket).
class GigePacketLoss : public ::testing::TestWithParam<std::tuple<double, bool>> {};

TEST_P(GigePacketLoss, EveryFrameIsCompletedIntactOrDroppedWithAReason) {
  const auto [loss, packet_socket] = GetParam();
  std::printf("stream method: %s\n", stream_method(packet_socket));
  auto sim = simulator(loss, 7);
  ASSERT_TRUE(sim);
  auto cam = camera(packet_socket);
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  const Streamed s = stream(*cam, 150, 40s);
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
  EXPECT_GE(st.frames.received.value(), 150u);
  EXPECT_TRUE(st.frames.conserved());
  // Completed frames reach pop(), but for those still queued when the stream stopped.
  EXPECT_LE(s.popped, st.frames.completed.value());
  EXPECT_GE(s.popped + vga().buffers, st.frames.completed.value());
  EXPECT_EQ(s.intact, s.popped) << "a completed frame with a wrong byte";
  if (loss == 0.0) {
    // The network loses nothing; the host itself may, when a loaded machine starves the
    // receiving thread for longer than its socket buffer lasts (seen once in ten runs under
    // two parallel builds): so not "no drop", but the bound below. Printed above.
    EXPECT_EQ(net.packets_lost, 0u);
  } else {
    EXPECT_GT(net.packets_lost, 0u);
    EXPECT_GT(st.resend_requests.value(), 0u);
    EXPECT_GT(st.resent_packets.value(), 0u);
  }
  // Resend must recover most frames that lost packets (without it, 1 % loss of ~220 packets a
  // frame leaves 11 % of frames whole, and 5 % none; a standard socket left at the kernel's
  // default buffer completed 44 % at no loss at all).
  EXPECT_GE(st.frames.completed.value() * 10, st.frames.received.value() * 9);
}

INSTANTIATE_TEST_SUITE_P(Loss, GigePacketLoss,
                         ::testing::Combine(::testing::Values(0.0, 0.01, 0.05), ::testing::Bool()),
                         [](const ::testing::TestParamInfo<std::tuple<double, bool>>& p) {
                           const double loss = std::get<0>(p.param);
                           return std::string(loss == 0.0   ? "NoLoss"
                                              : loss < 0.02 ? "OnePercent"
                                                            : "FivePercent") +
                                  (std::get<1>(p.param) ? "PacketSocketWherePermitted"
                                                        : "StandardSocket");
                         });

// The target is a first frame within 2 s of the camera's return (printed); the test allows
// 5 s, since a loaded machine (or a sanitizer) slows the reopening without anything wrong.
TEST(GigeCamera, ReconnectsSoonAfterTheCameraComesBack) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera();
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  const Streamed before = stream(*cam, 30, 30s);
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
  auto f = cam->pop(10s);
  const auto took = std::chrono::steady_clock::now() - back;
  ASSERT_TRUE(f) << "no frame after the camera came back";
  EXPECT_TRUE(lfr::hal::check_test_pattern(f->data, 640, 480, PixelFormat::mono8));
  ASSERT_TRUE(cam->release_frame(*f));
  std::printf("reconnect: first frame %.0f ms after the camera came back (target 2000 ms)\n",
              std::chrono::duration<double, std::milli>(took).count());
  EXPECT_LE(took, 5s);
  const auto received = cam->stats().frames.received.value();
  const Streamed after = stream(*cam, received + 30, 30s);
  EXPECT_EQ(after.intact, after.popped);
  ASSERT_TRUE(cam->stop());
  print_stats("reconnect", cam->stats());
  // One reconnect; under ThreadSanitizer's slowdown or a loaded machine the first frame after
  // it can come so late that the liveness probe, queued behind Aravis's own requests, misses
  // too, and the backend opens the camera once or twice more. A storm of reconnects (each new
  // connection undone by the last one's leftovers) is what this bounds.
  EXPECT_GE(cam->stats().reconnects.value(), 1u);
  EXPECT_LE(cam->stats().reconnects.value(), 3u);
  EXPECT_TRUE(cam->stats().frames.conserved());
}

// A camera that power-cycles while the backend streams, answering throughout (restart() is
// a restart of no length: the hardest case, since no probe ever fails): it comes back with
// no controller and no stream, and the backend must open it again. Both of Aravis's ways of
// receiving. The backend finalises the old connection before the new one speaks: the old
// one's last writes (its stream channel's port to 0, control given up) reaching the
// restarted camera after the new one set it up would silence it (what happened when the old
// objects were closed in the background while the new connection opened).
class GigeQuickRestart : public ::testing::TestWithParam<bool> {};

TEST_P(GigeQuickRestart, TheCameraIsOpenedAgainAndTheOldConnectionFallsSilentFirst) {
  const bool packet_socket = GetParam();
  std::printf("stream method: %s\n", stream_method(packet_socket));
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto cam = camera(packet_socket);
  ASSERT_TRUE(cam->acquire());
  ASSERT_TRUE(cam->configure(vga()));
  ASSERT_TRUE(cam->start());
  const Streamed before = stream(*cam, 20, 30s);
  EXPECT_EQ(before.intact, before.popped);
  const std::size_t writes_before = sim->control_writes().size();
  ASSERT_TRUE(sim->restart());
  const Streamed after = stream(*cam, cam->stats().frames.received.value() + 20, 30s);
  EXPECT_GE(after.popped, 15u) << "no frames after a quick restart";
  EXPECT_EQ(after.intact, after.popped);
  ASSERT_TRUE(cam->stop());
  print_stats("quick restart", cam->stats());
  EXPECT_GE(cam->stats().reconnects.value(), 1u);
  EXPECT_TRUE(cam->stats().frames.conserved());

  // Since the restart, each host socket's writes come in one run: none writes again once
  // another has begun (every connection of the backend has a socket of its own).
  const auto writes = sim->control_writes();
  ASSERT_LT(writes_before, writes.size());
  std::vector<std::uint32_t> runs;  // host ports, one per run
  for (std::size_t i = writes_before; i < writes.size(); ++i) {
    if (runs.empty() || runs.back() != writes[i].host_port) {
      runs.push_back(writes[i].host_port);
    }
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (std::size_t j = i + 1; j < runs.size(); ++j) {
      EXPECT_NE(runs[i], runs[j]) << "host port " << runs[i]
                                  << " wrote to the camera again after another connection";
    }
  }
  // The last connection holds the camera: its writes were all taken.
  for (std::size_t i = writes_before; i < writes.size(); ++i) {
    if (writes[i].host_port == runs.back()) {
      EXPECT_TRUE(writes[i].acknowledged) << "register 0x" << std::hex << writes[i].address;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(StreamMethod, GigeQuickRestart, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "PacketSocketWherePermitted" : "StandardSocket";
                         });

// The simulated network keeps hosts apart as a real one does: a second host cannot write to
// a camera that another controls (the camera ignores it), and the first streams on intact.
TEST(GigeCamera, ASecondHostCannotConfigureACameraAnotherControls) {
  auto sim = simulator();
  ASSERT_TRUE(sim);
  auto first = camera();
  ASSERT_TRUE(first->acquire());
  ASSERT_TRUE(first->configure(vga()));
  ASSERT_TRUE(first->start());
  EXPECT_GE(stream(*first, 5, 30s).popped, 1u);
  const auto before = sim->control_writes();
  ASSERT_FALSE(before.empty());
  const std::uint16_t first_port = before.front().host_port;
  auto second = camera();
  ASSERT_TRUE(second->acquire());  // Aravis opens it without control
  EXPECT_FALSE(second->configure(vga(PixelFormat::rgb8)));
  const auto tried = sim->control_writes();  // the second host's writes are in here
  // The first streams on, its frames still its own format (a taken rgb8 would have made
  // every one a wrong_geometry drop). Nothing was popped while the second host tried, so its
  // buffers filled (those frames are still queued) and later ones went as pool_exhausted:
  // popped until five frames the camera took after the attempt have come.
  const lfr::SteadyClock steady;
  const lfr::Timestamp attempted = steady.now();
  std::uint64_t popped = 0;
  std::uint64_t intact = 0;
  std::uint64_t after = 0;
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (after < 5 && std::chrono::steady_clock::now() < until) {
    auto f = first->pop(200ms);
    if (!f) {
      continue;
    }
    ++popped;
    after += f->info.host_time > attempted ? 1 : 0;
    intact += lfr::hal::check_test_pattern(f->data, f->info.width, f->info.height, f->info.format)
                  ? 1
                  : 0;
    EXPECT_TRUE(first->release_frame(*f));
  }
  EXPECT_EQ(after, 5u) << "no frames after the second host's attempt";
  EXPECT_EQ(intact, popped);
  ASSERT_TRUE(first->stop());
  print_stats("first host", first->stats());
  EXPECT_TRUE(first->stats().frames.conserved());
  std::size_t theirs = 0;
  for (std::size_t i = before.size(); i < tried.size(); ++i) {
    if (tried[i].host_port != first_port) {
      ++theirs;
      EXPECT_FALSE(tried[i].acknowledged)
          << "the second host wrote register 0x" << std::hex << tried[i].address;
    }
  }
  EXPECT_GT(theirs, 0u) << "the second host never tried to write";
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
  // 15 frames with nowhere to go (waited for by count: a loaded machine takes longer).
  const auto filled = sim->stats().frames;
  const auto hold_until = std::chrono::steady_clock::now() + 20s;
  while (sim->stats().frames < filled + 15 && std::chrono::steady_clock::now() < hold_until) {
    std::this_thread::sleep_for(10ms);
  }
  for (const auto& f : held) {
    ASSERT_TRUE(cam->release_frame(f));
  }
  const auto received = cam->stats().frames.received.value();
  const Streamed s = stream(*cam, received + 10, 30s);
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
  std::atomic<int> refused{0};  // frames release_frame() did not take back
  std::uint64_t at_10 = 0;
  std::atomic<std::uint64_t> from_10_to_100{0};
  static void on_frame(void* context, const lfr::hal::Frame& f) {
    auto& self = *static_cast<CallbackSink*>(context);
    if (lfr::hal::check_test_pattern(f.data, f.info.width, f.info.height, f.info.format)) {
      self.intact.fetch_add(1);
    }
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
  EXPECT_EQ(sink.refused.load(), 0);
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
  EXPECT_GE(stream(*cam, 10, 30s).popped, 1u);  // warm up
  const auto start = cam->stats().frames.received.value();
  const lfr::testing::AllocationGuard guard;
  const Streamed s = stream(*cam, start + 90, 30s);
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
