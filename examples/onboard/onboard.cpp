// What an onboard module does with lfr, in one page: configure from a file, start, hand each
// synchronised frame to the pipeline, take the results from a callback, stop, and check that
// every frame is accounted for.
//
//   lfr_onboard_example onboard.toml [frames]
//
// The frames here are the same still image (mid-grey with a darker square, no depth),
// submitted at the configured rate on the steady clock; a module submits what its cameras
// deliver (hal::RgbzAssembler's frames: colour with registered depth).
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "lfr/platform/steady_clock.hpp"
#include "lfr/recog/onboard/onboard.hpp"

namespace {

struct Tally {
  std::atomic<unsigned> results{0};
  std::atomic<unsigned> with_pose{0};
};

// On a worker's thread, once per processed frame: must not block (no I/O in a real module;
// push to a lock-free queue instead). Printing keeps the example short.
void on_result(void* context, const lfr::recog::PipelineResult& r) {
  auto& tally = *static_cast<Tally*>(context);
  tally.results.fetch_add(1);
  const auto& rec = r.recognition;
  if (rec.status == lfr::recog::RecognitionStatus::converged ||
      rec.status == lfr::recog::RecognitionStatus::deadline) {
    tally.with_pose.fetch_add(1);
  }
  std::printf("frame %u: %s, class %u, t = (%.3f, %.3f, %.3f) m, %s, %.1f ms%s\n", r.sequence,
              std::string(name(rec.status)).c_str(), unsigned{rec.class_id},
              double(rec.pose.translation.x), double(rec.pose.translation.y),
              double(rec.pose.translation.z), std::string(name(r.degradation)).c_str(),
              std::chrono::duration<double, std::milli>(r.finished - r.captured).count(),
              r.late ? ", late" : "");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s onboard.toml [frames]\n", argv[0]);
    return 2;
  }
  const unsigned frames =
      argc == 3 ? static_cast<unsigned>(std::strtoul(argv[2], nullptr, 10)) : 30;
  auto config = lfr::recog::load_onboard_config(argv[1]);
  if (!config) {
    std::fprintf(stderr, "%s\n", config.error().c_str());
    return 1;
  }
  Tally tally;
  config->pipeline.on_result = on_result;
  config->pipeline.on_result_context = &tally;
  lfr::SteadyClock clock;
  auto onboard = lfr::recog::Onboard::create(*config, clock);  // init: everything allocated
  if (!onboard) {
    std::fprintf(stderr, "%s\n", onboard.error().c_str());
    return 1;
  }
  lfr::recog::Pipeline& pipeline = (*onboard)->pipeline();
  for (const auto& report : pipeline.thread_reports()) {
    std::printf("worker thread: %s\n", report.describe().c_str());
  }
  const lfr::lf::Intrinsics k = config->camera;
  std::vector<std::uint8_t> rgb(3 * k.pixels(), 128);
  for (std::uint32_t y = k.height / 3; y < 2 * k.height / 3; ++y) {
    for (std::uint32_t x = k.width / 3; x < 2 * k.width / 3; ++x) {
      for (int c = 0; c < 3; ++c) {
        rgb[3 * (std::size_t{y} * k.width + x) + c] = 40;
      }
    }
  }
  if (!pipeline.start()) {
    return 1;
  }
  const auto period = std::chrono::duration_cast<lfr::Duration>(
      std::chrono::duration<double>(1.0 / config->pipeline.frame_rate_hz));
  auto next = clock.now();
  for (std::uint32_t i = 0; i < frames; ++i) {
    lfr::recog::PipelineFrame f;
    f.k = k;
    f.rgb = rgb;
    f.sequence = i;
    f.captured = clock.now();
    if (const auto queued = pipeline.submit(f); !queued) {
      // Counted as dropped, with its reason; a module logs it and goes on.
      std::printf("frame %u not queued: %s\n", i, std::string(message(queued.error())).c_str());
    }
    next += period;
    std::this_thread::sleep_for(next - clock.now());
  }
  pipeline.wait_idle();
  if (!pipeline.stop()) {
    return 1;
  }
  const auto& s = pipeline.stats();
  std::printf("received %llu, processed %llu, dropped %llu, late %llu, with a pose %u: %s\n",
              static_cast<unsigned long long>(s.received.value()),
              static_cast<unsigned long long>(s.processed.value()),
              static_cast<unsigned long long>(s.dropped_total()),
              static_cast<unsigned long long>(s.deadline_misses.value()), tally.with_pose.load(),
              s.conserved() ? "every frame accounted for" : "FRAMES UNACCOUNTED");
  return s.conserved() ? 0 : 1;
}
