#include "lfr/recog/pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

namespace lfr::recog {
namespace {

bool valid_config(const PipelineConfig& c) noexcept {
  const bool cpus_ok =
      c.cpu_count <= kMaxPipelineWorkers &&
      std::all_of(c.cpus.begin(), c.cpus.begin() + static_cast<std::ptrdiff_t>(c.cpu_count),
                  [](int cpu) { return cpu >= 0 && cpu < 1024; });
  return c.max_width >= 16 && c.max_height >= 16 && c.max_width <= 8192 && c.max_height <= 8192 &&
         std::isfinite(c.frame_rate_hz) && c.frame_rate_hz > 0.0 && c.frame_rate_hz <= 1000.0 &&
         c.latency_budget >= Duration::zero() && c.latency_budget <= std::chrono::seconds(60) &&
         c.margin >= Duration::zero() && c.work_budget >= Duration::zero() && c.workers >= 1 &&
         c.workers <= kMaxPipelineWorkers && c.queue >= 1 && c.queue <= kMaxPipelineQueue &&
         c.reduced_iterations >= 1 && cpus_ok && c.priority >= 0 && c.priority <= 99 &&
         c.budgets.front >= Duration::zero() && c.budgets.match >= Duration::zero() &&
         c.budgets.refine >= Duration::zero() && c.budgets.reduced_refine >= Duration::zero();
}

Duration from_ms(double ms) noexcept {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double, std::milli>(ms));
}

void raise_to(std::atomic<std::size_t>& high_water, std::size_t value) noexcept {
  std::size_t seen = high_water.load(std::memory_order_relaxed);
  while (value > seen && !high_water.compare_exchange_weak(seen, value)) {
  }
}

}  // namespace

std::uint64_t PipelineStats::dropped_total() const noexcept {
  std::uint64_t n = 0;
  for (const Counter& c : dropped) {
    n += c.value();
  }
  return n;
}

std::uint64_t PipelineStats::degraded() const noexcept {
  std::uint64_t n = 0;
  for (std::size_t l = 1; l < kDegradations; ++l) {
    n += levels[l].value();
  }
  return n;
}

Pipeline::Pipeline(const PipelineConfig& config, std::span<FrameProcessor* const> processors,
                   const Clock& clock)
    : config_(config),
      budget_(config.latency_budget > Duration::zero()
                  ? config.latency_budget
                  : from_ms(1000.0 * static_cast<double>(config.workers) / config.frame_rate_hz)),
      clock_(&clock),
      estimates_(config.budgets) {
  std::copy(processors.begin(), processors.end(), processors_.begin());
  const std::size_t slots = config.queue + config.workers;
  const std::size_t pixels = std::size_t{config.max_width} * config.max_height;
  slots_.resize(slots);
  for (Slot& s : slots_) {
    s.rgb.resize(3 * pixels);
    s.depth.resize(pixels);
  }
  free_.reserve(slots);
  for (std::size_t i = slots; i-- > 0;) {
    free_.push_back(i);
  }
  queued_.reserve(slots);
  for (std::size_t w = 0; w < config.workers; ++w) {
    results_.push_back(std::make_unique<ResultQueue>());
  }
}

expected<std::unique_ptr<Pipeline>, Error> Pipeline::create(
    const PipelineConfig& config, std::span<FrameProcessor* const> processors, const Clock& clock) {
  if (!valid_config(config) || processors.size() != config.workers ||
      std::any_of(processors.begin(), processors.end(),
                  [](const FrameProcessor* p) { return p == nullptr; })) {
    return unexpected(Error::invalid_input);
  }
  std::unique_ptr<Pipeline> p(new Pipeline(config, processors, clock));
  try {
    for (std::size_t w = 0; w < config.workers; ++w) {
      p->threads_.emplace_back([raw = p.get(), w] { raw->work(w); });
    }
  } catch (const std::system_error&) {
    return unexpected(Error::threads_unavailable);  // the destructor joins those started
  }
  // Each worker sets itself up (name, affinity, scheduling) before it waits for frames: its
  // report is there when create() returns.
  std::unique_lock lock(p->mutex_);
  p->idle_cv_.wait(lock, [&] { return p->ready_workers_ == config.workers; });
  return p;
}

Pipeline::~Pipeline() {
  {
    const std::lock_guard lock(mutex_);
    quit_ = true;
  }
  work_cv_.notify_all();
  for (std::thread& t : threads_) {
    t.join();
  }
}

expected<void, Error> Pipeline::start() noexcept {
  const std::lock_guard lock(mutex_);
  if (running_) {
    return unexpected(Error::wrong_state);
  }
  running_ = true;
  return {};
}

void Pipeline::count_drop(hal::DropReason reason) noexcept {
  stats_.dropped[static_cast<std::size_t>(reason)].add();
}

expected<void, Error> Pipeline::submit(const PipelineFrame& f) noexcept {
  std::size_t slot = 0;
  {
    const std::lock_guard lock(mutex_);
    if (!running_) {
      return unexpected(Error::wrong_state);
    }
    stats_.received.add();
    const std::size_t n = f.k.pixels();
    if (!f.k.valid() || f.k.width > config_.max_width || f.k.height > config_.max_height ||
        f.rgb.size() != 3 * n || (!f.depth.empty() && f.depth.size() != n)) {
      count_drop(hal::DropReason::wrong_geometry);
      return unexpected(Error::invalid_input);
    }
    if (free_.empty() || queued_.size() >= config_.queue) {
      drop_expired(clock_->now());
    }
    if (free_.empty() || queued_.size() >= config_.queue) {
      count_drop(hal::DropReason::pool_exhausted);
      return unexpected(Error::capacity_exceeded);
    }
    slot = free_.back();
    free_.pop_back();
  }
  // The slot is this call's alone until it is queued: the copy needs no lock.
  Slot& s = slots_[slot];
  std::memcpy(s.rgb.data(), f.rgb.data(), f.rgb.size());
  s.has_depth = !f.depth.empty();
  if (s.has_depth) {
    std::memcpy(s.depth.data(), f.depth.data(), f.depth.size_bytes());
  }
  s.k = f.k;
  s.roi = f.roi;
  s.sequence = f.sequence;
  s.trigger_id = f.trigger_id;
  // A frame without a capture time counts from now (its deadline must not be the epoch's).
  s.captured = f.captured != Timestamp{} ? f.captured : clock_->now();
  s.deadline = s.captured + budget_;
  {
    const std::lock_guard lock(mutex_);
    if (!running_) {  // stopped from another thread meanwhile
      free_.push_back(slot);
      count_drop(hal::DropReason::stopped);
      return {};
    }
    queued_.push_back(slot);
    raise_to(stats_.queue_high_water, queued_.size());
  }
  work_cv_.notify_one();
  return {};
}

void Pipeline::drop_queued_at(std::size_t i, hal::DropReason reason) noexcept {
  free_.push_back(queued_[i]);
  queued_[i] = queued_.back();
  queued_.pop_back();
  count_drop(reason);
}

void Pipeline::drop_expired(Timestamp now) noexcept {
  for (std::size_t i = queued_.size(); i-- > 0;) {
    if (slots_[queued_[i]].deadline <= now) {
      drop_queued_at(i, hal::DropReason::deadline_missed);
    }
  }
}

std::size_t Pipeline::take_earliest() noexcept {
  std::size_t best = 0;
  for (std::size_t i = 1; i < queued_.size(); ++i) {
    const Slot& a = slots_[queued_[i]];
    const Slot& b = slots_[queued_[best]];
    // Equal deadlines: the older frame first (sequence numbers wrap; captures tie rarely).
    if (a.deadline < b.deadline || (a.deadline == b.deadline && a.captured < b.captured)) {
      best = i;
    }
  }
  const std::size_t slot = queued_[best];
  queued_[best] = queued_.back();
  queued_.pop_back();
  return slot;
}

void Pipeline::work(std::size_t worker) noexcept {
  char name[16];
  std::snprintf(name, sizeof name, "lfr-pipe-%zu", worker);
  ThreadConfig tc;
  tc.name = name;
  int cpu = 0;
  if (config_.cpu_count > 0) {
    cpu = config_.cpus[worker % config_.cpu_count];
    tc.cpus = std::span(&cpu, 1);
  }
  tc.policy = config_.policy;
  tc.priority = config_.priority;
  tc.lock_memory = config_.lock_memory && worker == 0;
  const ThreadSetupReport report = setup_current_thread(tc);
  std::unique_lock lock(mutex_);
  reports_[worker] = report;
  ++ready_workers_;
  idle_cv_.notify_all();
  for (;;) {
    work_cv_.wait(lock, [&] { return quit_ || (running_ && !queued_.empty()); });
    if (quit_) {
      return;
    }
    const Timestamp now = clock_->now();
    drop_expired(now);
    if (queued_.empty()) {
      idle_cv_.notify_all();
      continue;
    }
    const std::size_t slot = take_earliest();
    const Duration left = work_end(slots_[slot].deadline, now) - now;
    Degradation level = Degradation::full;
    if (!estimates_.choose(left, level)) {
      // Not even the pre-stage fits: nothing useful can come of it in time.
      free_.push_back(slot);
      count_drop(hal::DropReason::deadline_missed);
      idle_cv_.notify_all();
      continue;
    }
    ++in_flight_;
    lock.unlock();
    run_job(worker, slot, level, now);
    lock.lock();
    free_.push_back(slot);
    --in_flight_;
    idle_cv_.notify_all();
  }
}

Timestamp Pipeline::work_end(Timestamp deadline, Timestamp started) const noexcept {
  const Timestamp end = deadline - config_.margin;
  return config_.work_budget > Duration::zero() ? std::min(end, started + config_.work_budget)
                                                : end;
}

void Pipeline::run_job(std::size_t worker, std::size_t slot, Degradation level,
                       Timestamp started) noexcept {
  const Slot& s = slots_[slot];
  RecogniserFrame frame;
  frame.k = s.k;
  frame.rgb = std::span<const std::uint8_t>(s.rgb).first(3 * s.k.pixels());
  if (s.has_depth) {
    frame.depth = std::span<const float>(s.depth).first(s.k.pixels());
  }
  frame.roi = s.roi;
  PipelineResult r;
  r.sequence = s.sequence;
  r.trigger_id = s.trigger_id;
  r.captured = s.captured;
  r.deadline = s.deadline;
  r.started = started;
  r.degradation = level;
  r.worker = static_cast<std::uint16_t>(worker);
  r.recognition = processors_[worker]->process(frame, Deadline(work_end(s.deadline, started)),
                                               limits_for(level, config_.reduced_iterations));
  r.finished = clock_->now();
  r.cut_short = r.recognition.status == RecognitionStatus::deadline;
  r.late = r.finished > s.deadline;
  // Only frames that ran their stages teach their costs: one with nothing to find (an empty
  // scene) ends early and would make the stages it never reached look free.
  const RecognitionStatus st = r.recognition.status;
  if (config_.adapt && (st == RecognitionStatus::converged || st == RecognitionStatus::deadline ||
                        st == RecognitionStatus::classified)) {
    // A frame cut short that still finished past its deadline had a stage that could not
    // stop sooner, such as the first batch of initial poses: its time is that stage's floor,
    // and teaches upward. (Overrunning the work budget alone does not: under overload the
    // frames that overran it still ended in time, and were better for their poses.)
    const bool overran = r.cut_short && r.late;
    const std::lock_guard lock(mutex_);
    estimates_.learn(level, r.recognition.ms, r.cut_short, overran);
  }
  const RecognitionTimes& ms = r.recognition.ms;
  const std::array<double, 5> stage_ms{ms.find, ms.prestage, ms.sift, ms.initialise, ms.refine};
  for (std::size_t i = 0; i < stage_ms.size(); ++i) {
    stats_.stages[i].record(from_ms(stage_ms[i]));
  }
  stats_.latency.record(r.finished - r.captured);
  stats_.queued.record(started - r.captured);
  stats_.levels[static_cast<std::size_t>(level)].add();
  if (r.cut_short) {
    stats_.cut_short.add();
  }
  if (r.late) {
    stats_.deadline_misses.add();
  }
  deliver(worker, r);
  // Last: once processed is counted, a stop() that follows finds the books balanced.
  stats_.processed.add();
}

void Pipeline::deliver(std::size_t worker, const PipelineResult& r) noexcept {
  if (config_.on_result != nullptr) {
    config_.on_result(config_.on_result_context, r);
  } else if (!results_[worker]->try_push(r)) {
    stats_.results_lost.add();
  }
}

bool Pipeline::poll(PipelineResult& out) noexcept {
  for (std::size_t i = 0; i < config_.workers; ++i) {
    const std::size_t w = (poll_next_ + i) % config_.workers;
    auto r = results_[w]->try_pop();
    if (r) {
      out = *r;
      poll_next_ = (w + 1) % config_.workers;
      return true;
    }
  }
  return false;
}

void Pipeline::wait_idle() noexcept {
  std::unique_lock lock(mutex_);
  idle_cv_.wait(lock, [&] { return queued_.empty() && in_flight_ == 0; });
}

expected<void, Error> Pipeline::stop() noexcept {
  std::unique_lock lock(mutex_);
  if (!running_) {
    return unexpected(Error::wrong_state);
  }
  running_ = false;
  while (!queued_.empty()) {
    drop_queued_at(queued_.size() - 1, hal::DropReason::stopped);
  }
  idle_cv_.wait(lock, [&] { return in_flight_ == 0; });
  return {};
}

StageBudgets Pipeline::budgets() const noexcept {
  const std::lock_guard lock(mutex_);
  return estimates_.budgets();
}

}  // namespace lfr::recog
