#pragma once
// The trigger for tests and the HIL runner: each simulated camera strobes `latency` after a
// pulse unless it is still busy with the previous exposure (`busy`: exposure plus readout),
// in which case it ignores the pulse, as a real camera does. Faults on demand: a camera that
// misses its next triggers. Time comes from the configured Clock (a SimulatedClock makes every
// test exact); wait_strobe() does not sleep: it returns the next strobe due within the
// timeout, or timeout.

#include <memory>

#include "lfr/hal/gpio/trigger.hpp"

namespace lfr::hal {

struct SimulatedCamera {
  std::uint32_t strobe_line = 0;
  Duration latency = std::chrono::microseconds(200);
  Duration busy = std::chrono::milliseconds(30);
};

class SimulatedTrigger final : public Trigger {
 public:
  // config.strobe_lines is taken from `cameras`.
  static expected<std::unique_ptr<SimulatedTrigger>, Error> create(
      TriggerConfig config, const std::vector<SimulatedCamera>& cameras);

  expected<std::uint32_t, Error> fire() override;
  expected<StrobeEvent, Error> wait_strobe(Duration timeout) override;
  [[nodiscard]] const TriggerStats& stats() const noexcept override { return book_.stats(); }

  // The camera on `strobe_line` ignores its next `n` triggers (a lost trigger).
  void miss_next(std::uint32_t strobe_line, std::uint32_t n) noexcept;

 private:
  struct Camera {
    SimulatedCamera spec;
    Timestamp busy_until{};
    std::uint32_t to_miss = 0;
  };
  SimulatedTrigger(TriggerConfig config, TriggerBook book)
      : config_(std::move(config)), book_(std::move(book)) {}

  TriggerConfig config_;
  TriggerBook book_;
  std::vector<Camera> cameras_;
  std::vector<StrobeEvent> due_;  // strobes to come, in time order; capacity fixed
  std::size_t due_count_ = 0;
  std::uint32_t next_id_ = 1;
  bool fired_once_ = false;
  Timestamp last_fire_{};
};

}  // namespace lfr::hal
