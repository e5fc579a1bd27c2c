#pragma once
// The trigger: one output line whose pulse starts the exposure of every camera on it, and
// input lines on which the cameras' strobes (exposure active) come back. Each pulse gets a
// trigger id (1, 2, ...); each strobe edge comes with its line, its count on that line and
// its time, and is matched to the trigger it answers, so that a trigger a camera did not take
// is detected (missed), and a strobe nobody asked for too (unexpected). A pulse sooner than
// the cameras can take another exposure (a burst) is refused rather than sent into a camera
// that would drop it.
//
// Backends: GpiodTrigger (libgpiod 1.6, real lines) and SimulatedTrigger (cameras with a
// latency and a busy time; for tests and the HIL runner, since kernel GPIO simulators are
// not available on CI machines). Capacity is fixed at create(); fire() and wait_strobe()
// allocate nothing.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "lfr/hal/error.hpp"
#include "lfr/platform/clock.hpp"
#include "lfr/platform/counter.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr::hal {

struct TriggerConfig {
  std::uint32_t output_line = 0;            // line offset on the chip
  std::vector<std::uint32_t> strobe_lines;  // one per camera; may be empty (no strobes)
  Duration pulse = std::chrono::microseconds(100);
  Duration min_interval = std::chrono::milliseconds(33);  // 1 / the cameras' fastest rate
  Duration max_latency = std::chrono::milliseconds(10);   // pulse to strobe, at most
  const Clock* clock = nullptr;                           // null: the steady clock
};

struct StrobeEvent {
  std::uint32_t line = 0;      // the input line's offset
  std::uint32_t sequence = 0;  // edges seen on that line: 1, 2, ...
  Timestamp time{};
  std::uint32_t trigger_id = 0;  // the trigger it answers; 0: none (unexpected)
};

struct TriggerStats {
  Counter fired;       // pulses sent
  Counter refused;     // fire() sooner than min_interval: not sent
  Counter strobes;     // strobe edges seen
  Counter missed;      // (trigger, camera) pairs without a strobe within max_latency
  Counter unexpected;  // strobes answering no trigger
};

class Trigger {
 public:
  Trigger() = default;
  Trigger(const Trigger&) = delete;
  Trigger& operator=(const Trigger&) = delete;
  virtual ~Trigger() = default;

  // Pulses the output line: the new trigger id, or trigger_too_soon (nothing sent).
  virtual expected<std::uint32_t, Error> fire() = 0;
  // The next strobe edge, matched to its trigger; timeout when none comes in time.
  virtual expected<StrobeEvent, Error> wait_strobe(Duration timeout) = 0;
  [[nodiscard]] virtual const TriggerStats& stats() const noexcept = 0;
};

// The matching both backends share: which trigger each strobe answers, and which triggers
// went unanswered. Per strobe line, the triggers not yet answered wait in a ring (capacity
// fixed at create()); a strobe answers the oldest one fired at most max_latency before it,
// and any older ones on that line are missed.
class TriggerBook {
 public:
  static expected<TriggerBook, Error> create(const TriggerConfig& config, std::size_t capacity);

  void fired(std::uint32_t id, Timestamp time) noexcept;
  // Fills in event.trigger_id (0 when it answers nothing) and counts it.
  void strobe(StrobeEvent& event) noexcept;
  // Triggers that waited longer than max_latency for a strobe are missed.
  void expire(Timestamp now) noexcept;
  [[nodiscard]] std::uint32_t next_sequence(std::uint32_t line) noexcept;
  [[nodiscard]] const TriggerStats& stats() const noexcept { return *stats_; }
  [[nodiscard]] TriggerStats& stats() noexcept { return *stats_; }

 private:
  struct Pending {
    std::uint32_t id = 0;
    Timestamp time{};
  };
  struct Line {
    std::uint32_t offset = 0;
    std::uint32_t sequence = 0;
    std::vector<Pending> ring;
    std::size_t head = 0;
    std::size_t count = 0;
  };
  TriggerBook() = default;
  Line* find(std::uint32_t offset) noexcept;
  void miss_front(Line& line) noexcept;

  Duration max_latency_{};
  std::vector<Line> lines_;
  std::unique_ptr<TriggerStats> stats_ = std::make_unique<TriggerStats>();  // atomics
};

}  // namespace lfr::hal
