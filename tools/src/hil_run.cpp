#include "hil_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include <unistd.h>
#include <glm/gtc/quaternion.hpp>

#include "eval_objects.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/platform/steady_clock.hpp"
#include "lfr/recog/onboard/onboard.hpp"
#include "model_cache.hpp"
#include "pose_error.hpp"
#include "pose_scene.hpp"

namespace lfr::tools {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kViewSize = 160;  // the database's views, as lfr eval pose trains them

Duration seconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}
double seconds_of(Duration d) {
  return std::chrono::duration<double>(d).count();
}

glm::quat rotation_of(const std::array<double, 6>& p) {
  const glm::vec3 v(static_cast<float>(glm::radians(p[3])), static_cast<float>(glm::radians(p[4])),
                    static_cast<float>(glm::radians(p[5])));
  const float angle = glm::length(v);
  return angle > 0.0f ? glm::angleAxis(angle, v / angle) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
}

// The object's pose at scenario time t inside `seg`: its centre moved linearly, its rotation
// slerped; `centre` is its bounding sphere's centre in the model frame.
lf::Pose pose_at(const TrajectorySegment& seg, double t, const glm::vec3& centre) {
  const float u =
      static_cast<float>(std::clamp((t - seg.from_s) / (seg.to_s - seg.from_s), 0.0, 1.0));
  const glm::vec3 a(seg.start[0], seg.start[1], seg.start[2]);
  const glm::vec3 b(seg.end[0], seg.end[1], seg.end[2]);
  const glm::quat q = glm::slerp(rotation_of(seg.start), rotation_of(seg.end), u);
  lf::Pose p;
  p.rotation = glm::mat3_cast(q);
  p.translation = a + u * (b - a) - p.rotation * centre;
  return p;
}

bool inside(const std::vector<TimeInterval>& intervals, double t) {
  return std::any_of(intervals.begin(), intervals.end(),
                     [t](const TimeInterval& i) { return t >= i.from_s && t < i.to_s; });
}

// The scenario's model names, as paths under the model folders given.
expected<std::vector<std::string>, std::string> model_specs(const Scenario& sc,
                                                            const std::vector<std::string>& dirs) {
  std::vector<std::string> specs;
  for (const std::string& name : sc.models) {
    std::string found;
    for (const std::string& d : dirs) {
      if (fs::exists(fs::path(d) / name)) {
        found = (fs::path(d) / name).string();
        break;
      }
    }
    if (found.empty()) {
      return unexpected("no model '" + name + "' in the model folders given (--models)");
    }
    specs.push_back(found);
  }
  return specs;
}

// Simulated time for the HIL: the steady clock's pace while frames are processed (so that
// deadlines, degradation and latency behave as they would), jumping over the idle time
// between frames (so that a run takes the processing time alone). Monotonic: it only skips
// forward.
class IdleSkippingClock final : public Clock {
 public:
  [[nodiscard]] Timestamp now() const noexcept override {
    return steady_.now() + Duration(offset_.load(std::memory_order_acquire));
  }
  // Moves to `t` at once when that is ahead (the pipeline must be idle: nobody is timing).
  void skip_to(Timestamp t) noexcept {
    const Duration ahead = t - now();
    if (ahead > Duration::zero()) {
      offset_.fetch_add(ahead.count(), std::memory_order_acq_rel);
    }
  }

 private:
  SteadyClock steady_;
  std::atomic<std::int64_t> offset_{0};
};

// Competing threads that spin while switched on: the overload fault.
class BusyThreads {
 public:
  explicit BusyThreads(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      threads_.emplace_back([this] {
        while (!quit_.load()) {
          if (!on_.load()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
          }
        }
      });
    }
  }
  ~BusyThreads() {
    quit_ = true;
    for (std::thread& t : threads_) {
      t.join();
    }
  }
  BusyThreads(const BusyThreads&) = delete;
  BusyThreads& operator=(const BusyThreads&) = delete;
  void set(bool on) { on_ = on; }

 private:
  std::atomic<bool> on_{false};
  std::atomic<bool> quit_{false};
  std::vector<std::thread> threads_;
};

std::string drop_name(recog::Error e) {
  return std::string(hal::name(e == recog::Error::invalid_input ? hal::DropReason::wrong_geometry
                                                                : hal::DropReason::pool_exhausted));
}

void score(HilFrame& f, const EvalObjects& objects) {
  const recog::Recognition& r = f.result->recognition;
  const bool answered = r.status == recog::RecognitionStatus::converged ||
                        r.status == recog::RecognitionStatus::deadline;
  if (f.truth_class < 0) {
    f.class_ok = r.status == recog::RecognitionStatus::no_match;
    return;
  }
  f.class_ok =
      (answered || r.status == recog::RecognitionStatus::classified) && r.class_id == f.truth_class;
  if (answered && f.class_ok) {
    const auto c = static_cast<std::size_t>(f.truth_class);
    const double diameter = 2.0 * objects.objects[c].sphere.radius;
    f.add_d = pose_error(r.pose, f.truth, objects.points[c], objects.symmetric[c]) / diameter;
  }
}

void summarise(HilRun& run, const recog::PipelineStats& stats, std::uint64_t lost_in_transfer,
               const Scenario& sc) {
  HilSummary& s = run.summary;
  s.processed = stats.processed.value();
  s.dropped.clear();
  if (lost_in_transfer > 0) {
    s.dropped[std::string(hal::name(hal::DropReason::incomplete_transfer))] = lost_in_transfer;
  }
  for (const hal::DropReason r : hal::kAllDropReasons) {
    if (stats.dropped_for(r) > 0) {
      s.dropped[std::string(hal::name(r))] += stats.dropped_for(r);
    }
  }
  std::uint64_t dropped = 0;
  for (const auto& [reason, n] : s.dropped) {
    dropped += n;
  }
  s.conserved = stats.conserved() && s.frames_received == s.processed + dropped &&
                s.frames_triggered == s.frames_received + s.not_sent;
  s.deadline_misses = stats.deadline_misses.value();
  s.degraded = stats.degraded();
  s.cut_short = stats.cut_short.value();
  for (const recog::Degradation l : recog::kAllDegradations) {
    s.levels[std::string(recog::name(l))] = stats.levels[static_cast<std::size_t>(l)].value();
  }
  s.queue_high_water = stats.queue_high_water.load();
  std::size_t with_object = 0;
  std::size_t class_ok = 0;
  std::size_t add_ok = 0;
  std::size_t empty = 0;
  std::size_t empty_ok = 0;
  std::vector<double> ms;
  for (const HilFrame& f : run.frames) {
    if (!f.result) {
      continue;
    }
    ms.push_back(f.ms);
    if (f.truth_class >= 0) {
      ++with_object;
      class_ok += f.class_ok ? 1 : 0;
      add_ok += f.add_d < 0.1 ? 1 : 0;
    } else {
      ++empty;
      empty_ok += f.class_ok ? 1 : 0;
    }
  }
  s.class_accuracy = with_object > 0 ? double(class_ok) / double(with_object) : 0.0;
  s.add_01d = with_object > 0 ? double(add_ok) / double(with_object) : 0.0;
  s.empty_correct = empty > 0 ? double(empty_ok) / double(empty) : 1.0;
  s.ms_p50 = percentile(ms, 0.5);
  s.ms_p99 = percentile(ms, 0.99);
  s.ms_max = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
  s.resume_s.reset();
  for (const TimeInterval& d : sc.faults.disconnects) {
    const auto first = std::find_if(run.frames.begin(), run.frames.end(), [&](const HilFrame& f) {
      return f.t_s >= d.to_s && f.result.has_value();
    });
    if (first != run.frames.end()) {
      // In scenario time: its trigger after the camera's return, plus its latency (the
      // simulated clock may run ahead of scenario time where frames took longer than a period).
      const double resumed = first->t_s - d.to_s + first->ms / 1000.0;
      s.resume_s = std::max(s.resume_s.value_or(0.0), resumed);
    }
  }
}

// The process's resident memory (Linux: /proc/self/statm's second field, in pages).
double resident_mb() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) {
    return 0.0;
  }
  unsigned long long size = 0;
  unsigned long long resident = 0;
  const int read = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  return read == 2 ? double(resident) * double(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0) : 0.0;
}

HilSample sample_of(std::uint64_t frame, const recog::PipelineStats& stats,
                    std::uint64_t lost_in_transfer) {
  HilSample s;
  s.frame = frame;
  s.received = stats.received.value() + lost_in_transfer;
  s.processed = stats.processed.value();
  s.dropped = stats.dropped_total() + lost_in_transfer;
  s.deadline_misses = stats.deadline_misses.value();
  s.degraded = stats.degraded();
  s.queue_high_water = stats.queue_high_water.load();
  s.rss_mb = resident_mb();
  return s;
}

// Monotonic counters, and the high-water mark and memory after warm-up and at the end.
void summarise_samples(const std::vector<HilSample>& samples, HilSummary& s) {
  s.monotonic = true;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const HilSample& a = samples[i - 1];
    const HilSample& b = samples[i];
    s.monotonic = s.monotonic && b.frame >= a.frame && b.received >= a.received &&
                  b.processed >= a.processed && b.dropped >= a.dropped &&
                  b.deadline_misses >= a.deadline_misses && b.degraded >= a.degraded &&
                  b.queue_high_water >= a.queue_high_water;
  }
  if (samples.empty()) {
    return;
  }
  const HilSample& warm = samples[samples.size() / 10];
  s.queue_high_water_warm = warm.queue_high_water;
  s.rss_mb_warm = warm.rss_mb;
  s.rss_mb_end = samples.back().rss_mb;
}

std::vector<std::string> check_thresholds(const HilSummary& s, const HilThresholds& t) {
  std::vector<std::string> failed;
  const auto at_least = [&](const char* name, double value, const std::optional<double>& limit) {
    if (limit && value < *limit) {
      failed.push_back(std::string(name) + ": " + std::to_string(value) + " < " +
                       std::to_string(*limit));
    }
  };
  const auto at_most = [&](const char* name, double value, const std::optional<double>& limit) {
    if (limit && value > *limit) {
      failed.push_back(std::string(name) + ": " + std::to_string(value) + " > " +
                       std::to_string(*limit));
    }
  };
  at_least("class_accuracy", s.class_accuracy, t.class_accuracy);
  at_least("add_01d", s.add_01d, t.add_01d);
  at_most("ms_p99", s.ms_p99, t.ms_p99);
  if (t.deadline_misses) {
    at_most("deadline_misses", double(s.deadline_misses), double(*t.deadline_misses));
  }
  if (t.resume_within_s) {
    if (!s.resume_s) {
      failed.push_back("resume_within_s: no frame was processed after a disconnect");
    } else {
      at_most("resume_within_s", *s.resume_s, t.resume_within_s);
    }
  }
  at_most("rss_growth_mb", s.rss_mb_end - s.rss_mb_warm, t.rss_growth_mb);
  if (!s.conserved) {
    failed.push_back("conserved: frames unaccounted for");
  }
  if (!s.monotonic) {
    failed.push_back("monotonic: a counter went backwards");
  }
  return failed;
}

// What a run stands on: the objects, the onboard pipeline over their light fields, and a
// rasteriser per object for the frames.
struct Rig {
  EvalObjects objects;
  std::unique_ptr<recog::Onboard> onboard;
  std::vector<lf::MeshRasteriser> rasterisers;
};

expected<Rig, std::string> load_rig(const Scenario& sc, const HilOptions& opt, const Clock& clock) {
  auto specs = model_specs(sc, opt.models);
  if (!specs) {
    return unexpected(specs.error());
  }
  auto objects = load_eval_objects(*specs, sc.cameras, sc.resolution, sc.symmetric, opt.cache);
  if (!objects) {
    return unexpected(objects.error());
  }
  auto db = cached_database(objects->light_fields, sc.views, kViewSize, opt.cache);
  if (!db) {
    return unexpected(db.error());
  }
  recog::OnboardConfig oc;
  oc.database = *db;
  oc.light_fields = objects->light_fields;
  oc.camera = sc.camera;
  oc.pipeline = sc.pipeline;
  oc.recogniser = sc.recogniser;
  auto onboard = recog::Onboard::create(oc, clock);
  if (!onboard) {
    return unexpected(onboard.error());
  }
  Rig rig{std::move(*objects), std::move(*onboard), {}};
  for (const SceneObject& o : rig.objects.objects) {
    auto r = lf::MeshRasteriser::create(o.mesh, sc.camera.width, sc.camera.height);
    if (!r) {
      return unexpected(o.name + ": cannot rasterise: " + std::string(lf::message(r.error())));
    }
    rig.rasterisers.push_back(std::move(*r));
  }
  return rig;
}

int class_of(const EvalObjects& objects, const std::string& name) {
  return static_cast<int>(std::find(objects.names.begin(), objects.names.end(), name) -
                          objects.names.begin());
}

// Frame f of the scene at scenario time t: the object the trajectory has in view rendered at
// its pose (f's truth), on black, the depth with ToF noise.
expected<void, std::string> make_frame(const Scenario& sc, Rig& rig, double t, HilFrame& f,
                                       lf::ViewImage& image) {
  const double tt = sc.repeat_s > 0.0 ? std::fmod(t, sc.repeat_s) : t;  // trajectory time
  const auto seg =
      std::find_if(sc.trajectory.begin(), sc.trajectory.end(),
                   [tt](const TrajectorySegment& s) { return tt >= s.from_s && tt < s.to_s; });
  std::fill(image.rgb.begin(), image.rgb.end(), std::uint8_t{0});
  std::fill(image.depth.begin(), image.depth.end(), 0.0f);
  if (seg != sc.trajectory.end()) {
    f.truth_class = class_of(rig.objects, seg->object);
    const SceneObject& o = rig.objects.objects[static_cast<std::size_t>(f.truth_class)];
    f.truth = pose_at(*seg, tt, o.sphere.centre);
    if (!rig.rasterisers[static_cast<std::size_t>(f.truth_class)].render(sc.camera, f.truth,
                                                                         image.buffers())) {
      return unexpected(o.name + ": the rasteriser refused the frame's pose");
    }
  }
  if (sc.depth && sc.noise) {
    add_depth_noise(image.depth, sc.camera.width, sc.camera.height, sc.seed * 1000003 + f.sequence);
  }
  return {};
}

// Frame f as the host hands it over, captured at `now` (the capture clock jumped as the
// scenario says by then).
recog::PipelineFrame pipeline_frame(const Scenario& sc, const lf::ViewImage& image,
                                    const HilFrame& f, Timestamp now) {
  double offset = 0.0;
  for (const TimestampJump& j : sc.faults.timestamp_jumps) {
    offset += f.t_s >= j.at_s ? j.by_s : 0.0;
  }
  recog::PipelineFrame pf;
  pf.k = sc.camera;
  pf.rgb = image.rgb;
  if (sc.depth) {
    pf.depth = image.depth;
  }
  pf.sequence = f.sequence;
  pf.trigger_id = f.sequence + 1;
  pf.captured = now + seconds(offset);
  if (pf.captured == Timestamp{}) {
    pf.captured += Duration(1);  // zero means "now" to the pipeline; this frame has a time
  }
  return pf;
}

std::string setup_summary(recog::Pipeline& pipeline) {
  std::string out;
  for (const auto& report : pipeline.thread_reports()) {
    std::string d = report.describe();
    std::replace(d.begin(), d.end(), '\n', ' ');
    while (!d.empty() && d.back() == ' ') {
      d.pop_back();
    }
    out += (out.empty() ? "" : "; ") + d;
  }
  return out;
}

}  // namespace

expected<EvalObjects, std::string> load_scenario_objects(const Scenario& sc,
                                                         const HilOptions& opt) {
  auto specs = model_specs(sc, opt.models);
  if (!specs) {
    return unexpected(specs.error());
  }
  return load_eval_objects(*specs, sc.cameras, sc.resolution, sc.symmetric, opt.cache);
}

expected<HilRun, std::string> run_scenario(const Scenario& sc, const HilOptions& opt,
                                           const HilProgress& progress) {
  const bool realtime = opt.realtime.value_or(sc.realtime);
  IdleSkippingClock simulated;
  SteadyClock steady;
  const Clock& clock = realtime ? static_cast<const Clock&>(steady) : simulated;
  auto rig = load_rig(sc, opt, clock);
  if (!rig) {
    return unexpected(rig.error());
  }
  const EvalObjects* objects = &rig->objects;
  recog::Pipeline& pipeline = rig->onboard->pipeline();
  HilRun run;
  run.names = objects->names;
  run.thread_setup = setup_summary(pipeline);
  const double fps = sc.pipeline.frame_rate_hz;
  const std::uint64_t total =
      opt.frames.value_or(static_cast<std::uint64_t>(std::llround(sc.duration_s * fps)));
  run.frames.resize(total);
  const std::uint64_t sample_every = std::max<std::uint64_t>(1, total / 100);
  run.samples.reserve(total / sample_every + 2);
  lf::ViewImage image(sc.camera.pixels());
  std::mt19937_64 faults(sc.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  BusyThreads busy(sc.faults.busy_threads);
  std::uint64_t lost_in_transfer = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  if (!pipeline.start()) {
    return unexpected("the pipeline would not start");
  }
  const Timestamp t0 = clock.now();
  recog::PipelineResult result;
  const auto collect = [&] {
    while (pipeline.poll(result)) {
      if (result.sequence < run.frames.size()) {
        HilFrame& f = run.frames[result.sequence];
        f.result = result;
        f.fate = "processed";
        f.ms = std::chrono::duration<double, std::milli>(result.finished - result.captured).count();
        score(f, *objects);
      }
    }
  };
  for (std::uint64_t i = 0; i < total; ++i) {
    const double t = static_cast<double>(i) / fps;
    const Timestamp release = t0 + seconds(t);
    if (realtime) {
      for (Timestamp now = clock.now(); now < release; now = clock.now()) {
        std::this_thread::sleep_for(release - now);
      }
    } else {
      simulated.skip_to(release);  // the pipeline is idle: the last frame was waited for
    }
    busy.set(t >= sc.faults.busy.from_s && t < sc.faults.busy.to_s);
    HilFrame& f = run.frames[i];
    f.sequence = static_cast<std::uint32_t>(i);
    f.t_s = t;
    ++run.summary.frames_triggered;
    const bool missed = unit(faults) < sc.faults.trigger_loss;
    const bool lost = unit(faults) < sc.faults.frame_loss;
    if (inside(sc.faults.disconnects, t) || missed) {
      f.fate = "not_sent";
      ++run.summary.not_sent;
      continue;
    }
    if (auto made = make_frame(sc, *rig, t, f, image); !made) {
      return unexpected(made.error());
    }
    ++run.summary.frames_received;
    if (lost) {
      f.fate = std::string(hal::name(hal::DropReason::incomplete_transfer));
      ++lost_in_transfer;
      continue;
    }
    const auto submitted = pipeline.submit(pipeline_frame(sc, image, f, clock.now()));
    // Until a result says otherwise: a frame taken that never comes back was dropped late.
    f.fate = submitted ? std::string("deadline_missed") : drop_name(submitted.error());
    if (!realtime) {
      pipeline.wait_idle();  // simulated time: each frame done before the idle time is skipped
    }
    collect();
    if ((i + 1) % sample_every == 0) {
      run.samples.push_back(sample_of(i + 1, pipeline.stats(), lost_in_transfer));
    }
    const auto wall = std::chrono::steady_clock::now();
    if (progress && wall - last_progress >= std::chrono::seconds(1)) {
      last_progress = wall;
      summarise(run, pipeline.stats(), lost_in_transfer, sc);
      progress(i + 1, total, run.summary);
    }
  }
  pipeline.wait_idle();
  if (!pipeline.stop()) {
    return unexpected("the pipeline would not stop");
  }
  collect();
  busy.set(false);
  run.samples.push_back(sample_of(total, pipeline.stats(), lost_in_transfer));
  summarise(run, pipeline.stats(), lost_in_transfer, sc);
  summarise_samples(run.samples, run.summary);
  run.summary.wall_s = seconds_of(std::chrono::steady_clock::now() - wall0);
  run.failed = check_thresholds(run.summary, sc.thresholds);
  if (progress) {
    progress(total, total, run.summary);
  }
  return run;
}

}  // namespace lfr::tools
