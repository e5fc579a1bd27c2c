#include "lfr/hal/gpio/gpiod_trigger.hpp"

#include <gpiod.h>

#include <thread>

#include "lfr/platform/steady_clock.hpp"

namespace lfr::hal {
namespace {

const SteadyClock kSteadyClock;
constexpr std::size_t kPendingPerLine = 8;
constexpr const char* kConsumer = "lfr";

}  // namespace

struct GpiodTrigger::Impl {
  TriggerConfig config;
  TriggerBook book;
  gpiod_chip* chip = nullptr;
  gpiod_line* output = nullptr;
  gpiod_line_bulk strobes{};
  std::uint32_t next_id = 1;
  bool fired_once = false;
  Timestamp last_fire{};

  Impl(TriggerConfig c, TriggerBook b) : config(std::move(c)), book(std::move(b)) {}
  ~Impl() {
    if (chip != nullptr) {
      gpiod_chip_close(chip);  // releases every requested line
    }
  }
};

expected<std::unique_ptr<GpiodTrigger>, Error> GpiodTrigger::create(const std::string& chip,
                                                                    const TriggerConfig& config) {
  if (config.strobe_lines.size() > GPIOD_LINE_BULK_MAX_LINES || config.pulse.count() <= 0 ||
      config.min_interval.count() < 0) {
    return unexpected(Error::invalid_configuration);
  }
  auto book = TriggerBook::create(config, kPendingPerLine);
  if (!book) {
    return unexpected(book.error());
  }
  auto impl = std::make_unique<Impl>(config, std::move(*book));
  if (impl->config.clock == nullptr) {
    impl->config.clock = &kSteadyClock;
  }
  impl->chip = gpiod_chip_open_lookup(chip.c_str());
  if (impl->chip == nullptr) {
    return unexpected(Error::device_not_found);
  }
  impl->output = gpiod_chip_get_line(impl->chip, config.output_line);
  if (impl->output == nullptr) {
    return unexpected(Error::device_not_found);
  }
  if (gpiod_line_request_output(impl->output, kConsumer, 0) != 0) {
    return unexpected(Error::io_error);  // in use by another consumer
  }
  gpiod_line_bulk_init(&impl->strobes);
  for (const std::uint32_t offset : config.strobe_lines) {
    gpiod_line* line = gpiod_chip_get_line(impl->chip, offset);
    if (line == nullptr) {
      return unexpected(Error::device_not_found);
    }
    if (gpiod_line_request_rising_edge_events(line, kConsumer) != 0) {
      return unexpected(Error::io_error);
    }
    gpiod_line_bulk_add(&impl->strobes, line);
  }
  return std::unique_ptr<GpiodTrigger>(new GpiodTrigger(std::move(impl)));
}

GpiodTrigger::GpiodTrigger(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GpiodTrigger::~GpiodTrigger() = default;

expected<std::uint32_t, Error> GpiodTrigger::fire() {
  Impl& s = *impl_;
  const Timestamp now = s.config.clock->now();
  if (s.fired_once && now - s.last_fire < s.config.min_interval) {
    s.book.stats().refused.add();
    return unexpected(Error::trigger_too_soon);
  }
  if (gpiod_line_set_value(s.output, 1) != 0) {
    return unexpected(Error::io_error);
  }
  std::this_thread::sleep_for(s.config.pulse);
  const bool low = gpiod_line_set_value(s.output, 0) == 0;
  s.fired_once = true;
  s.last_fire = now;
  const std::uint32_t id = s.next_id++;
  s.book.fired(id, now);
  if (!low) {
    return unexpected(Error::io_error);  // sent, but the line may be stuck high
  }
  return id;
}

expected<StrobeEvent, Error> GpiodTrigger::wait_strobe(Duration timeout) {
  Impl& s = *impl_;
  if (gpiod_line_bulk_num_lines(&s.strobes) == 0) {
    return unexpected(Error::timeout);
  }
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  const timespec wait{static_cast<time_t>(ns / 1'000'000'000),
                      static_cast<long>(ns % 1'000'000'000)};
  gpiod_line_bulk ready{};
  const int r = gpiod_line_event_wait_bulk(&s.strobes, &wait, &ready);
  if (r < 0) {
    return unexpected(Error::io_error);
  }
  if (r == 0 || gpiod_line_bulk_num_lines(&ready) == 0) {
    s.book.expire(s.config.clock->now());
    return unexpected(Error::timeout);
  }
  gpiod_line* line = gpiod_line_bulk_get_line(&ready, 0);
  gpiod_line_event event{};
  if (gpiod_line_event_read(line, &event) != 0) {
    return unexpected(Error::io_error);
  }
  StrobeEvent e;
  e.line = gpiod_line_offset(line);
  e.sequence = s.book.next_sequence(e.line);
  e.time = from_ns(std::int64_t{event.ts.tv_sec} * 1'000'000'000 + event.ts.tv_nsec);
  s.book.strobe(e);
  return e;
}

const TriggerStats& GpiodTrigger::stats() const noexcept {
  return impl_->book.stats();
}

}  // namespace lfr::hal
