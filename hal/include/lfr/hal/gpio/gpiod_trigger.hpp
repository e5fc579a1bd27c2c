#pragma once
// The trigger on real GPIO lines through libgpiod 1.6 (the kernel's character device): the
// output line is pulsed high for config.pulse, strobe lines are requested for rising-edge
// events, whose kernel timestamps (CLOCK_MONOTONIC, Linux >= 5.7, the steady clock's) become
// the events' times. Built only with LFR_WITH_GPIOD; otherwise create() says so.

#include <memory>
#include <string>

#include "lfr/hal/gpio/trigger.hpp"

namespace lfr::hal {

class GpiodTrigger final : public Trigger {
 public:
  // chip: a name, path or number as gpiod_chip_open_lookup takes ("gpiochip0",
  // "/dev/gpiochip0", "0"). device_not_found: no such chip or line; io_error: a line is busy;
  // backend_unavailable: built without libgpiod.
  static expected<std::unique_ptr<GpiodTrigger>, Error> create(const std::string& chip,
                                                               const TriggerConfig& config);
  ~GpiodTrigger() override;

  expected<std::uint32_t, Error> fire() override;
  expected<StrobeEvent, Error> wait_strobe(Duration timeout) override;
  [[nodiscard]] const TriggerStats& stats() const noexcept override;

  struct Impl;

 private:
  explicit GpiodTrigger(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfr::hal
