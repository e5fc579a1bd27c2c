#include "hil_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include <glm/gtc/quaternion.hpp>

#include "eval_objects.hpp"
#include "hil_gige.hpp"
#include "lfr/lf/offline/mesh_rasteriser.hpp"
#include "lfr/lf/render/view_image.hpp"
#include "lfr/platform/steady_clock.hpp"
#include "lfr/recog/onboard/onboard.hpp"
#include "model_cache.hpp"
#include "pose_error.hpp"
#include "pose_scene.hpp"
#include "resident_memory.hpp"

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

// Frames the host lost before the pipeline, by reason (what the camera dropped, what the
// rig did not pass on).
using HostDrops = std::map<std::string, std::uint64_t>;

std::uint64_t total_of(const HostDrops& drops) {
  std::uint64_t n = 0;
  for (const auto& [reason, count] : drops) {
    n += count;
  }
  return n;
}

void summarise(HilRun& run, const recog::PipelineStats& stats, const HostDrops& host,
               const Scenario& sc) {
  HilSummary& s = run.summary;
  s.processed = stats.processed.value();
  s.dropped.clear();
  for (const auto& [reason, n] : host) {
    if (n > 0) {
      s.dropped[reason] += n;
    }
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

HilSample sample_of(std::uint64_t frame, const recog::PipelineStats& stats,
                    std::uint64_t host_drops) {
  HilSample s;
  s.frame = frame;
  s.received = stats.received.value() + host_drops;
  s.processed = stats.processed.value();
  s.dropped = stats.dropped_total() + host_drops;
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
  // camera.tof = "usb": the ToF camera's own (on umockdev's thread), and its scratch.
  std::vector<lf::MeshRasteriser> tof_rasterisers;
  std::vector<float> tof_z;
  std::vector<std::uint8_t> tof_mask;
  std::vector<float> tof_ray;  // per pixel: the ray's length per metre of z, made once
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
  Rig rig{std::move(*objects), std::move(*onboard), {}, {}, {}, {}, {}};
  for (const SceneObject& o : rig.objects.objects) {
    auto r = lf::MeshRasteriser::create(o.mesh, sc.camera.width, sc.camera.height);
    if (!r) {
      return unexpected(o.name + ": cannot rasterise: " + std::string(lf::message(r.error())));
    }
    rig.rasterisers.push_back(std::move(*r));
    if (sc.tof_usb) {
      const lf::Intrinsics k = tof_camera(sc);
      auto t = lf::MeshRasteriser::create(o.mesh, k.width, k.height);
      if (!t) {
        return unexpected(o.name + ": cannot rasterise: " + std::string(lf::message(t.error())));
      }
      rig.tof_rasterisers.push_back(std::move(*t));
    }
  }
  if (sc.tof_usb) {  // the ToF camera's buffers, shared by every object
    const lf::Intrinsics k = tof_camera(sc);
    rig.tof_z.assign(k.pixels(), 0.0f);
    rig.tof_mask.assign(k.pixels(), 0);
    rig.tof_ray.resize(k.pixels());
    for (std::uint32_t v = 0; v < k.height; ++v) {
      for (std::uint32_t u = 0; u < k.width; ++u) {
        const float x = (static_cast<float>(u) - k.cx) / k.fx;
        const float y = (static_cast<float>(v) - k.cy) / k.fy;
        rig.tof_ray[std::size_t{v} * k.width + u] = std::sqrt(1.0f + x * x + y * y);
      }
    }
  }
  return rig;
}

int class_of(const EvalObjects& objects, const std::string& name) {
  return static_cast<int>(std::find(objects.names.begin(), objects.names.end(), name) -
                          objects.names.begin());
}

// The object the trajectory has in view at scenario time t (-1: none) and its pose.
struct InView {
  int object = -1;
  lf::Pose pose;
};

InView in_view_at(const Scenario& sc, const Rig& rig, double t) {
  const double tt = sc.repeat_s > 0.0 ? std::fmod(t, sc.repeat_s) : t;  // trajectory time
  const auto seg =
      std::find_if(sc.trajectory.begin(), sc.trajectory.end(),
                   [tt](const TrajectorySegment& s) { return tt >= s.from_s && tt < s.to_s; });
  InView v;
  if (seg != sc.trajectory.end()) {
    v.object = class_of(rig.objects, seg->object);
    v.pose =
        pose_at(*seg, tt, rig.objects.objects[static_cast<std::size_t>(v.object)].sphere.centre);
  }
  return v;
}

// The scene at scenario time t (frame `sequence`): the object the trajectory has in view
// rendered at its pose (the truth, class -1 for none), on black, the depth with ToF noise.
expected<void, std::string> render_scene(const Scenario& sc, Rig& rig, double t,
                                         std::uint64_t sequence, int& truth_class, lf::Pose& truth,
                                         const lf::ViewBuffers& out) {
  const InView in_view = in_view_at(sc, rig, t);
  std::fill(out.rgb.begin(), out.rgb.end(), std::uint8_t{0});
  std::fill(out.depth.begin(), out.depth.end(), 0.0f);
  truth_class = in_view.object;
  if (in_view.object >= 0) {
    const SceneObject& o = rig.objects.objects[static_cast<std::size_t>(truth_class)];
    truth = in_view.pose;
    if (!rig.rasterisers[static_cast<std::size_t>(truth_class)].render(sc.camera, truth, out)) {
      return unexpected(o.name + ": the rasteriser refused the frame's pose");
    }
  }
  if (sc.depth && sc.noise) {
    add_depth_noise(out.depth, sc.camera.width, sc.camera.height, sc.seed * 1000003 + sequence);
  }
  return {};
}

// What the ToF camera (camera.tof = "usb", left of the colour camera by the baseline) sees at
// scenario time t: each pixel's distance along its ray (0: nothing) and the reflectance of a
// matt surface there. The sensor's noise is the ToF simulator's, on the device's side.
void render_tof(const Scenario& sc, Rig& rig, double t, std::span<float> distance_m,
                std::span<float> reflectance) {
  constexpr float kReflectance = 0.7f;
  const lf::Intrinsics k = tof_camera(sc);
  const InView in_view = in_view_at(sc, rig, t);
  std::fill(rig.tof_z.begin(), rig.tof_z.end(), 0.0f);
  if (in_view.object >= 0) {
    const auto c = static_cast<std::size_t>(in_view.object);
    lf::Pose pose = in_view.pose;
    pose.translation.x += sc.tof_baseline_m;  // x_tof = x_rgb + baseline along x
    if (!rig.tof_rasterisers[c].render(k, pose, {{}, rig.tof_z, rig.tof_mask})) {
      std::fill(rig.tof_z.begin(), rig.tof_z.end(), 0.0f);  // refused: nothing seen
    }
  }
  for (std::size_t i = 0; i < rig.tof_z.size(); ++i) {
    distance_m[i] = rig.tof_z[i] * rig.tof_ray[i];
    reflectance[i] = rig.tof_z[i] > 0.0f ? kReflectance : 0.0f;
  }
}

// Frame f as the host hands it over, captured at `now` (the capture clock jumped as the
// scenario says by then).
recog::PipelineFrame pipeline_frame(const Scenario& sc, std::span<const std::uint8_t> rgb,
                                    std::span<const float> depth, const HilFrame& f,
                                    std::uint32_t trigger_id, Timestamp now) {
  double offset = 0.0;
  for (const TimestampJump& j : sc.faults.timestamp_jumps) {
    offset += f.t_s >= j.at_s ? j.by_s : 0.0;
  }
  recog::PipelineFrame pf;
  pf.k = sc.camera;
  pf.rgb = rgb;
  if (sc.depth) {
    pf.depth = depth;
  }
  pf.sequence = f.sequence;
  pf.trigger_id = trigger_id;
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

// What feeding the pipeline needs, whichever way the frames come.
struct Feed {
  const Scenario& sc;
  Rig& rig;
  recog::Pipeline& pipeline;
  HilRun& run;
  const Clock& clock;
  IdleSkippingClock* simulated;  // null in real time
  BusyThreads& busy;
  const HilProgress& progress;
  Timestamp t0{};
  std::uint64_t total = 0;  // frames the run is for
  std::uint64_t sample_every = 1;
  HostDrops host;
  std::chrono::steady_clock::time_point last_progress = std::chrono::steady_clock::now();
  recog::PipelineResult result;

  Feed(const Scenario& s, Rig& r, recog::Pipeline& p, HilRun& h, const Clock& c,
       IdleSkippingClock* sim, BusyThreads& b, const HilProgress& pr)
      : sc(s), rig(r), pipeline(p), run(h), clock(c), simulated(sim), busy(b), progress(pr) {}

  // Takes the results waiting and scores them.
  void collect() {
    while (pipeline.poll(result)) {
      if (result.sequence < run.frames.size()) {
        HilFrame& f = run.frames[result.sequence];
        f.result = result;
        f.fate = "processed";
        f.ms = std::chrono::duration<double, std::milli>(result.finished - result.captured).count();
        score(f, rig.objects);
      }
    }
  }
  // After frame `done`: a sample now and then, progress once a second.
  void tick(std::uint64_t done) {
    if (done % sample_every == 0) {
      run.samples.push_back(sample_of(done, pipeline.stats(), total_of(host)));
    }
    const auto wall = std::chrono::steady_clock::now();
    if (progress && wall - last_progress >= std::chrono::seconds(1)) {
      last_progress = wall;
      summarise(run, pipeline.stats(), host, sc);
      progress(done, total, run.summary);
    }
  }
  // Hands frame f over; its fate until a result says otherwise.
  void submit(HilFrame& f, std::span<const std::uint8_t> rgb, std::span<const float> depth,
              std::uint32_t trigger_id, Timestamp captured) {
    const auto submitted = pipeline.submit(pipeline_frame(sc, rgb, depth, f, trigger_id, captured));
    // A frame taken that never comes back was dropped late.
    f.fate = submitted ? std::string("deadline_missed") : drop_name(submitted.error());
  }
};

// The rig renders each frame and hands it over, with the scenario's faults on the way.
expected<void, std::string> feed_direct(Feed& x) {
  const Scenario& sc = x.sc;
  const double fps = sc.pipeline.frame_rate_hz;
  lf::ViewImage image(sc.camera.pixels());
  std::mt19937_64 faults(sc.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uint64_t& lost = x.host[std::string(hal::name(hal::DropReason::incomplete_transfer))];
  for (std::uint64_t i = 0; i < x.total; ++i) {
    const double t = static_cast<double>(i) / fps;
    const Timestamp release = x.t0 + seconds(t);
    if (x.simulated == nullptr) {
      for (Timestamp now = x.clock.now(); now < release; now = x.clock.now()) {
        std::this_thread::sleep_for(release - now);
      }
    } else {
      x.simulated->skip_to(release);  // the pipeline is idle: the last frame was waited for
    }
    x.busy.set(t >= sc.faults.busy.from_s && t < sc.faults.busy.to_s);
    HilFrame& f = x.run.frames[i];
    f.sequence = static_cast<std::uint32_t>(i);
    f.t_s = t;
    ++x.run.summary.frames_triggered;
    const bool missed = unit(faults) < sc.faults.trigger_loss;
    const bool lost_now = unit(faults) < sc.faults.frame_loss;
    if (inside(sc.faults.disconnects, t) || missed) {
      f.fate = "not_sent";
      ++x.run.summary.not_sent;
      continue;
    }
    if (auto made = render_scene(sc, x.rig, t, i, f.truth_class, f.truth, image.buffers()); !made) {
      return unexpected(made.error());
    }
    ++x.run.summary.frames_received;
    if (lost_now) {
      f.fate = std::string(hal::name(hal::DropReason::incomplete_transfer));
      ++lost;
      continue;
    }
    x.submit(f, image.rgb, image.depth, f.sequence + 1, x.clock.now());
    if (x.simulated != nullptr) {
      x.pipeline.wait_idle();  // simulated time: each frame done before the idle time is skipped
    }
    x.collect();
    x.tick(i + 1);
  }
  return {};
}

// After a run over GigE: what the camera and the rig did with the frames the scene showed.
void account_gige(Feed& x, const GigeScene& scene) {
  const GigeSceneStats g = scene.stats();
  const hal::CameraStats& cs = scene.camera_stats();
  HilSummary& s = x.run.summary;
  // Every edge the trigger fired: those lost on the line, refused (no camera) and the
  // exposures lost on the network are not sent.
  s.frames_triggered = g.edges;
  s.frames_received = cs.frames.received.value();
  s.not_sent = s.frames_triggered > s.frames_received ? s.frames_triggered - s.frames_received : 0;
  // Completed but never handed over: still queued when the run ended, no depth to pair with
  // (camera.tof = "usb"), or untraceable (no tag).
  for (const hal::DropReason r : hal::kAllDropReasons) {
    x.host[std::string(hal::name(r))] += cs.frames.dropped_for(r) + scene.colour_dropped_for(r);
  }
  x.host[std::string(hal::name(hal::DropReason::unpaired))] += g.untagged;
  if (x.sc.tof_usb) {
    s.tof = scene.tof_stats();
  }
  s.gige = HilGigeStats{cs.missing_packets.value(), cs.resend_requests.value(),
                        cs.resent_packets.value(), cs.reconnects.value(), g.trigger_mismatches};
  x.run.frames.resize(std::min<std::size_t>(x.run.frames.size(), g.shown));
  for (HilFrame& f : x.run.frames) {
    if (f.fate.empty()) {
      f.fate = "not_received";  // lost on the way: the camera's drops say why
    }
  }
}

// The colour frames through the simulated GigE camera and the GigE backend (real time).
expected<void, std::string> feed_gige(Feed& x) {
  const Scenario& sc = x.sc;
  const std::size_t pixels = sc.camera.pixels();
  std::vector<std::uint8_t> mask(pixels);  // the fake camera's thread's
  SceneRender render = [&sc, &rig = x.rig, &mask](double t, std::uint64_t index,
                                                  std::span<std::uint8_t> rgb, ShownFrame& shown) {
    if (!render_scene(sc, rig, t, index, shown.truth_class, shown.truth,
                      {rgb, shown.depth, mask})) {
      shown.truth_class = -1;  // the rasteriser refused: counted as an empty view
    }
  };
  GigeSceneOptions options{
      sc.camera, sc.pipeline.frame_rate_hz, sc.faults.packet_loss, sc.faults.trigger_loss, sc.seed,
      {}};
  if (sc.tof_usb) {
    options.tof.camera = tof_camera(sc);
    options.tof.baseline_m = sc.tof_baseline_m;
    options.tof.render = [&sc, &rig = x.rig](double t, std::span<float> distance_m,
                                             std::span<float> reflectance) {
      render_tof(sc, rig, t, distance_m, reflectance);
    };
  }
  auto scene = GigeScene::create(options, std::move(render), x.clock, x.t0);
  if (!scene) {
    return unexpected(scene.error());
  }
  x.run.frames.resize(x.total + static_cast<std::uint64_t>(sc.pipeline.frame_rate_hz));  // slack
  std::vector<std::uint8_t> rgb(3 * pixels);
  ShownFrame shown;
  shown.depth.resize(pixels);
  hal::FrameInfo info;
  const double end_s = static_cast<double>(x.total) / sc.pipeline.frame_rate_hz;
  std::uint64_t popped = 0;
  for (double t = 0.0; t < end_s; t = seconds_of(x.clock.now() - x.t0)) {
    if (auto plugged = (*scene)->plug(!inside(sc.faults.disconnects, t)); !plugged) {
      return unexpected(plugged.error());
    }
    x.busy.set(t >= sc.faults.busy.from_s && t < sc.faults.busy.to_s);
    if ((*scene)->next(std::chrono::milliseconds(20), rgb, shown, info)) {
      if (shown.index >= x.run.frames.size()) {
        ++x.host[std::string(hal::name(hal::DropReason::stopped))];  // past the run's end
      } else {
        HilFrame& f = x.run.frames[shown.index];
        f.sequence = static_cast<std::uint32_t>(shown.index);
        f.t_s = shown.t_s;
        f.truth_class = shown.truth_class;
        f.truth = shown.truth;
        x.submit(f, rgb, shown.depth, info.trigger_id, info.host_time);
      }
      x.tick(++popped);
    }
    x.collect();
  }
  (*scene)->stop();
  account_gige(x, **scene);
  return {};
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
  if (sc.gige && !realtime) {
    return unexpected(sc.name +
                      ": camera.transport \"gige\" runs in real time only (Aravis's "
                      "threads keep the steady clock)");
  }
  IdleSkippingClock simulated;
  SteadyClock steady;
  const Clock& clock = realtime ? static_cast<const Clock&>(steady) : simulated;
  auto rig = load_rig(sc, opt, clock);
  if (!rig) {
    return unexpected(rig.error());
  }
  recog::Pipeline& pipeline = rig->onboard->pipeline();
  HilRun run;
  run.names = rig->objects.names;
  run.thread_setup = setup_summary(pipeline);
  const std::uint64_t total = opt.frames.value_or(
      static_cast<std::uint64_t>(std::llround(sc.duration_s * sc.pipeline.frame_rate_hz)));
  run.frames.resize(total);
  BusyThreads busy(sc.faults.busy_threads);
  Feed x(sc, *rig, pipeline, run, clock, realtime ? nullptr : &simulated, busy, progress);
  x.total = total;
  x.sample_every = std::max<std::uint64_t>(1, total / 100);
  run.samples.reserve(total / x.sample_every + 2);
  const auto wall0 = std::chrono::steady_clock::now();
  if (!pipeline.start()) {
    return unexpected("the pipeline would not start");
  }
  x.t0 = clock.now();
  if (auto fed = sc.gige ? feed_gige(x) : feed_direct(x); !fed) {
    return unexpected(fed.error());
  }
  pipeline.wait_idle();
  if (!pipeline.stop()) {
    return unexpected("the pipeline would not stop");
  }
  x.collect();
  busy.set(false);
  run.samples.push_back(sample_of(total, pipeline.stats(), total_of(x.host)));
  summarise(run, pipeline.stats(), x.host, sc);
  summarise_samples(run.samples, run.summary);
  run.summary.wall_s = seconds_of(std::chrono::steady_clock::now() - wall0);
  run.failed = check_thresholds(run.summary, sc.thresholds);
  if (progress) {
    progress(total, total, run.summary);
  }
  return run;
}

}  // namespace lfr::tools
