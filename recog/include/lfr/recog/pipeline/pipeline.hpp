#pragma once
// recog::Pipeline: synchronised camera frames in, recognitions out, each frame a job with a
// deadline on the platform clock.
//
//   submit(frame) -- copied into a slot --> queue (earliest deadline first) --> N workers
//        |                                                                      |
//        +-- dropped: wrong_geometry, pool_exhausted, deadline_missed, stopped  +--> result
//
// A frame's deadline is its capture time plus the latency budget. A worker takes the queued
// frame whose deadline is nearest, asks the stage estimates (StageEstimates, learned from the
// frames before) what fits in the time left, and runs the recogniser at the first level of
// the degradation ladder that does: the whole recognition, fewer refinement iterations, no
// refinement, the pre-stage only. A frame for which not even the pre-stage fits is dropped
// `deadline_missed`, as is one still queued when its deadline passes. The recogniser itself
// is anytime: a refinement the deadline catches returns its best pose (status `deadline`).
// Each result says the level it ran at, whether the deadline cut it, and whether it came late.
//
// Every frame submitted while started ends processed or dropped with a reason; at every stop
// `received == processed + sum(dropped)` (stats().conserved()). Every time read goes through
// the Clock given, so the same code runs in real and in simulated time. Everything is sized at
// create() (slots, queues, the workers' threads and setup); from start() to stop() nothing
// allocates (with processors that do not).
//
// Threads: submit() from one producer at a time (a camera's callback or its consumer loop),
// poll() from one consumer at a time; results go either to the callback (on the worker's
// thread, which it must not block) or to per-worker lock-free queues that poll() drains.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "lfr/hal/core/frame.hpp"
#include "lfr/lf/geometry/view.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/counter.hpp"
#include "lfr/platform/expected.hpp"
#include "lfr/platform/latency_histogram.hpp"
#include "lfr/platform/spsc_queue.hpp"
#include "lfr/platform/thread_setup.hpp"
#include "lfr/recog/error.hpp"
#include "lfr/recog/pipeline/frame_processor.hpp"
#include "lfr/recog/pipeline/stage_budgets.hpp"

namespace lfr::recog {

inline constexpr std::size_t kMaxPipelineWorkers = 8;
inline constexpr std::size_t kMaxPipelineQueue = 64;
inline constexpr std::size_t kPipelineResultQueue = 32;  // per worker, for poll()

struct PipelineResult;
using ResultCallback = void (*)(void* context, const PipelineResult& result);

struct PipelineConfig {
  std::uint32_t max_width = 640;  // the largest frame
  std::uint32_t max_height = 480;
  double frame_rate_hz = 30.0;
  // Capture to result. Zero: one frame period per worker (what keeps up at that rate).
  Duration latency_budget{std::chrono::milliseconds(100)};
  // Kept back from the recogniser's deadline, for handing the result on.
  Duration margin{std::chrono::milliseconds(1)};
  // What one frame may spend from its start, at most (the recogniser is anytime: it takes
  // all the time it is given); zero: up to its deadline. Latency stays near this while the
  // deadline stays the hard limit.
  Duration work_budget{};
  std::size_t workers = 1;               // threads (1 .. 8), one processor each
  std::size_t queue = 4;                 // frames waiting to be taken (1 .. 64)
  std::uint32_t reduced_iterations = 8;  // the refinement's cap at `fewer_iterations`
  StageBudgets budgets{};                // the stage estimates' start
  bool adapt = true;                     // false: the estimates stay as configured
  // The workers' threads: worker i on cpus[i % cpu_count] when cpu_count > 0, at `policy`
  // and `priority` (what the system refuses is reported, not fatal); lock_memory: mlockall.
  std::array<int, kMaxPipelineWorkers> cpus{};
  std::size_t cpu_count = 0;
  SchedPolicy policy = SchedPolicy::normal;
  int priority = 0;
  bool lock_memory = false;
  ResultCallback on_result = nullptr;  // null: results wait for poll()
  void* on_result_context = nullptr;
};

// One frame as the cameras gave it; submit() copies it, so the caller may hand its buffers
// back at once.
struct PipelineFrame {
  lf::Intrinsics k;                   // its width and height are the frame's
  std::span<const std::uint8_t> rgb;  // RGB8, width * height * 3
  std::span<const float> depth;       // registered to the colour image, metres; empty: none
  std::optional<Roi> roi;             // a detector's box, if there is one
  std::uint32_t sequence = 0;
  std::uint32_t trigger_id = 0;
  // When the exposure was triggered (the deadline counts from it); zero: when submitted.
  Timestamp captured{};
};

struct PipelineResult {
  std::uint32_t sequence = 0;
  std::uint32_t trigger_id = 0;
  Timestamp captured{};
  Timestamp deadline{};
  Timestamp started{};   // when a worker took it
  Timestamp finished{};  // when its recognition returned
  Degradation degradation = Degradation::full;
  bool cut_short = false;  // the recogniser's deadline stopped it (best pose so far)
  bool late = false;       // finished after its deadline
  std::uint16_t worker = 0;
  Recognition recognition;
};

struct PipelineStats {
  Counter received;  // frames submitted while started
  Counter processed;
  std::array<Counter, hal::kDropReasons> dropped;
  std::array<Counter, kDegradations> levels;  // processed frames by the level they ran at
  Counter cut_short;
  Counter deadline_misses;   // processed, but after the deadline
  Counter results_lost;      // processed, but the poll() queue had no room for the result
  LatencyHistogram latency;  // capture to result, processed frames
  LatencyHistogram queued;   // capture to start
  std::array<LatencyHistogram, 5> stages;  // find, prestage, sift, initialise, refine
  std::atomic<std::size_t> queue_high_water{0};

  [[nodiscard]] std::uint64_t dropped_total() const noexcept;
  [[nodiscard]] std::uint64_t dropped_for(hal::DropReason r) const noexcept {
    return dropped[static_cast<std::size_t>(r)].value();
  }
  // Processed below `full`.
  [[nodiscard]] std::uint64_t degraded() const noexcept;
  // received == processed + sum(dropped): holds whenever the pipeline is stopped (while it
  // runs, the difference is the frames inside it).
  [[nodiscard]] bool conserved() const noexcept {
    return received.value() == processed.value() + dropped_total();
  }
};

class Pipeline {
 public:
  // One processor per worker (each must outlive the pipeline). invalid_input for a
  // configuration out of range or a processor count other than `workers`;
  // threads_unavailable when a worker thread cannot be started.
  static expected<std::unique_ptr<Pipeline>, Error> create(
      const PipelineConfig& config, std::span<FrameProcessor* const> processors,
      const Clock& clock);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // wrong_state when started already.
  expected<void, Error> start() noexcept;
  // Queues a frame (copied). wrong_state when not started (the frame is not counted);
  // otherwise counted, and when it cannot be queued dropped with a reason and refused:
  // invalid_input (wrong_geometry: size, intrinsics, spans) or capacity_exceeded
  // (pool_exhausted: the queue is full of frames still in time).
  expected<void, Error> submit(const PipelineFrame& frame) noexcept;
  // The next result waiting (results go to poll() when there is no callback).
  [[nodiscard]] bool poll(PipelineResult& out) noexcept;
  // Blocks until no frame is queued or being processed.
  void wait_idle() noexcept;
  // Lets the frames being processed finish, drops those still queued (`stopped`). After it
  // stats().conserved() holds. wrong_state when not started.
  expected<void, Error> stop() noexcept;

  [[nodiscard]] const PipelineStats& stats() const noexcept { return stats_; }
  [[nodiscard]] StageBudgets budgets() const noexcept;
  [[nodiscard]] std::span<const ThreadSetupReport> thread_reports() const noexcept {
    return std::span(reports_).first(config_.workers);
  }
  [[nodiscard]] const PipelineConfig& config() const noexcept { return config_; }
  [[nodiscard]] Duration latency_budget() const noexcept { return budget_; }

 private:
  struct Slot {
    std::vector<std::uint8_t> rgb;
    std::vector<float> depth;
    lf::Intrinsics k;
    bool has_depth = false;
    std::optional<Roi> roi;
    std::uint32_t sequence = 0;
    std::uint32_t trigger_id = 0;
    Timestamp captured{};
    Timestamp deadline{};
  };
  using ResultQueue = SpscQueue<PipelineResult, kPipelineResultQueue>;

  Pipeline(const PipelineConfig& config, std::span<FrameProcessor* const> processors,
           const Clock& clock);
  void work(std::size_t worker) noexcept;
  // With mutex_ held: the queued slot with the nearest deadline, taken off the queue.
  std::size_t take_earliest() noexcept;
  // With mutex_ held: drops queued frames whose deadline has passed.
  void drop_expired(Timestamp now) noexcept;
  void drop_queued_at(std::size_t i, hal::DropReason reason) noexcept;
  void run_job(std::size_t worker, std::size_t slot, Degradation level, Timestamp started) noexcept;
  void deliver(std::size_t worker, const PipelineResult& r) noexcept;
  // When a frame started at `started` must stop working: its deadline less the margin, or
  // the work budget's end if that comes first.
  [[nodiscard]] Timestamp work_end(Timestamp deadline, Timestamp started) const noexcept;
  void count_drop(hal::DropReason reason) noexcept;

  PipelineConfig config_;
  Duration budget_;
  std::array<FrameProcessor*, kMaxPipelineWorkers> processors_{};
  const Clock* clock_;
  std::vector<Slot> slots_;
  std::vector<std::size_t> free_;    // slot indices; capacity fixed at create
  std::vector<std::size_t> queued_;  // slot indices, unordered; capacity fixed at create
  std::vector<std::unique_ptr<ResultQueue>> results_;
  std::array<ThreadSetupReport, kMaxPipelineWorkers> reports_{};
  std::vector<std::thread> threads_;
  StageEstimates estimates_;
  PipelineStats stats_;
  mutable std::mutex mutex_;
  std::condition_variable work_cv_;  // a frame queued, or quitting
  std::condition_variable idle_cv_;  // a worker finished a frame, or set itself up
  std::size_t in_flight_ = 0;        // guarded by mutex_
  std::size_t ready_workers_ = 0;    // guarded by mutex_
  bool running_ = false;             // guarded by mutex_
  bool quit_ = false;                // guarded by mutex_
  std::size_t poll_next_ = 0;        // the consumer's
};

}  // namespace lfr::recog
