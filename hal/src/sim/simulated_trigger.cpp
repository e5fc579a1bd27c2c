#include "lfr/hal/sim/simulated_trigger.hpp"

#include <algorithm>

#include "lfr/platform/steady_clock.hpp"

namespace lfr::hal {
namespace {

const SteadyClock kSteadyClock;
constexpr std::size_t kPendingPerCamera = 8;

}  // namespace

expected<std::unique_ptr<SimulatedTrigger>, Error> SimulatedTrigger::create(
    TriggerConfig config, const std::vector<SimulatedCamera>& cameras) {
  config.strobe_lines.clear();
  for (const SimulatedCamera& c : cameras) {
    if (c.latency.count() < 0 || c.busy.count() < 0 ||
        std::count(config.strobe_lines.begin(), config.strobe_lines.end(), c.strobe_line) != 0) {
      return unexpected(Error::invalid_configuration);
    }
    config.strobe_lines.push_back(c.strobe_line);
  }
  if (config.clock == nullptr) {
    config.clock = &kSteadyClock;
  }
  if (config.min_interval.count() < 0) {
    return unexpected(Error::invalid_configuration);
  }
  auto book = TriggerBook::create(config, kPendingPerCamera);
  if (!book) {
    return unexpected(book.error());
  }
  std::unique_ptr<SimulatedTrigger> t(new SimulatedTrigger(std::move(config), std::move(*book)));
  for (const SimulatedCamera& c : cameras) {
    t->cameras_.push_back({c, Timestamp{}, 0});
  }
  t->due_.resize(cameras.size() * kPendingPerCamera);
  return t;
}

expected<std::uint32_t, Error> SimulatedTrigger::fire() {
  const Timestamp now = config_.clock->now();
  if (fired_once_ && now - last_fire_ < config_.min_interval) {
    book_.stats().refused.add();
    return unexpected(Error::trigger_too_soon);
  }
  fired_once_ = true;
  last_fire_ = now;
  const std::uint32_t id = next_id_++;
  book_.fired(id, now);
  for (Camera& c : cameras_) {
    if (now < c.busy_until) {
      continue;  // still exposing or reading out: the pulse is lost on it
    }
    if (c.to_miss > 0) {
      --c.to_miss;
      continue;
    }
    c.busy_until = now + c.spec.busy;
    if (due_count_ == due_.size()) {
      continue;  // nobody collects the strobes: drop the newest, as a full FIFO would
    }
    StrobeEvent e;
    e.line = c.spec.strobe_line;
    e.time = now + c.spec.latency;
    // Keep time order: insert behind every strobe due no later.
    std::size_t at = due_count_;
    while (at > 0 && due_[at - 1].time > e.time) {
      due_[at] = due_[at - 1];
      --at;
    }
    due_[at] = e;
    ++due_count_;
  }
  return id;
}

expected<StrobeEvent, Error> SimulatedTrigger::wait_strobe(Duration timeout) {
  const Timestamp now = config_.clock->now();
  if (due_count_ == 0 || due_[0].time > now + timeout) {
    book_.expire(now);
    return unexpected(Error::timeout);
  }
  StrobeEvent e = due_[0];
  std::copy(due_.begin() + 1, due_.begin() + static_cast<std::ptrdiff_t>(due_count_), due_.begin());
  --due_count_;
  e.sequence = book_.next_sequence(e.line);
  book_.strobe(e);
  return e;
}

void SimulatedTrigger::miss_next(std::uint32_t strobe_line, std::uint32_t n) noexcept {
  for (Camera& c : cameras_) {
    if (c.spec.strobe_line == strobe_line) {
      c.to_miss += n;
    }
  }
}

}  // namespace lfr::hal
