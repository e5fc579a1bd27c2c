#include "lfr/platform/log.hpp"

#include <algorithm>
#include <cstdarg>
#include <cstring>
#include <new>

namespace lfr {

struct Log::State {
  struct Cell {
    std::atomic<std::uint64_t> sequence{0};
    LogRecord record;
  };

  const Clock* clock = nullptr;
  std::unique_ptr<Cell[]> cells;
  std::size_t mask = 0;
  std::atomic<std::uint8_t> min_level{0};
  alignas(64) std::atomic<std::uint64_t> enqueue{0};
  alignas(64) std::uint64_t dequeue = 0;  // only the drainer touches it
  alignas(64) std::atomic<std::uint64_t> written{0};
  std::atomic<std::uint64_t> dropped{0};
};

std::string_view level_name(LogLevel level) noexcept {
  switch (level) {
    case LogLevel::debug:
      return "DEBUG";
    case LogLevel::info:
      return "INFO";
    case LogLevel::warning:
      return "WARN";
    case LogLevel::error:
      return "ERROR";
  }
  return "?";
}

expected<Log, Error> Log::create(const Clock& clock, std::size_t capacity) {
  if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
    return unexpected(Error::invalid_argument);
  }
  auto state = std::unique_ptr<State>(new (std::nothrow) State);
  if (!state) {
    return unexpected(Error::out_of_memory);
  }
  state->cells.reset(new (std::nothrow) State::Cell[capacity]);
  if (!state->cells) {
    return unexpected(Error::out_of_memory);
  }
  for (std::size_t i = 0; i < capacity; ++i) {
    state->cells[i].sequence.store(i, std::memory_order_relaxed);
  }
  state->clock = &clock;
  state->mask = capacity - 1;
  return Log(std::move(state));
}

Log::Log(std::unique_ptr<State> state) noexcept : state_(std::move(state)) {}
Log::Log(Log&&) noexcept = default;
Log& Log::operator=(Log&&) noexcept = default;
Log::~Log() = default;

LogRecord* Log::claim(LogLevel level, std::uint64_t& ticket) noexcept {
  State& s = *state_;
  if (static_cast<std::uint8_t>(level) < s.min_level.load(std::memory_order_relaxed)) {
    return nullptr;
  }
  std::uint64_t pos = s.enqueue.load(std::memory_order_relaxed);
  for (;;) {
    State::Cell& cell = s.cells[pos & s.mask];
    const std::uint64_t seq = cell.sequence.load(std::memory_order_acquire);
    const auto diff = static_cast<std::int64_t>(seq - pos);
    if (diff == 0) {
      if (s.enqueue.compare_exchange_weak(pos, pos + 1, std::memory_order_relaxed)) {
        ticket = pos;
        cell.record.time = s.clock->now();
        cell.record.level = level;
        return &cell.record;
      }
    } else if (diff < 0) {
      // The drainer has not freed this cell yet: the ring is full.
      s.dropped.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    } else {
      pos = s.enqueue.load(std::memory_order_relaxed);
    }
  }
}

void Log::publish(std::uint64_t ticket) noexcept {
  State& s = *state_;
  s.cells[ticket & s.mask].sequence.store(ticket + 1, std::memory_order_release);
  s.written.fetch_add(1, std::memory_order_relaxed);
}

bool Log::write(LogLevel level, const char* format, ...) noexcept {
  std::uint64_t ticket = 0;
  LogRecord* record = claim(level, ticket);
  if (record == nullptr) {
    return false;
  }
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(record->text, kLogMessageCapacity, format, args);
  va_end(args);
  const std::size_t wanted = n < 0 ? 0 : static_cast<std::size_t>(n);
  record->truncated = wanted >= kLogMessageCapacity;
  record->length = static_cast<std::uint16_t>(std::min(wanted, kLogMessageCapacity - 1));
  publish(ticket);
  return true;
}

bool Log::write_text(LogLevel level, std::string_view text) noexcept {
  std::uint64_t ticket = 0;
  LogRecord* record = claim(level, ticket);
  if (record == nullptr) {
    return false;
  }
  const std::size_t n = std::min(text.size(), kLogMessageCapacity - 1);
  std::memcpy(record->text, text.data(), n);
  record->text[n] = '\0';
  record->truncated = n < text.size();
  record->length = static_cast<std::uint16_t>(n);
  publish(ticket);
  return true;
}

bool Log::take(LogRecord& out) noexcept {
  State& s = *state_;
  State::Cell& cell = s.cells[s.dequeue & s.mask];
  if (cell.sequence.load(std::memory_order_acquire) != s.dequeue + 1) {
    return false;  // empty, or the next writer has claimed but not yet published
  }
  out = cell.record;
  cell.sequence.store(s.dequeue + s.mask + 1, std::memory_order_release);
  ++s.dequeue;
  return true;
}

std::size_t Log::drain_to(std::FILE* file) noexcept {
  std::size_t n = 0;
  LogRecord record;
  while (take(record)) {
    const double seconds = static_cast<double>(to_ns(record.time)) * 1e-9;
    const std::string_view level = level_name(record.level);
    std::fprintf(file, "[%12.6f] %-5.*s %.*s%s\n", seconds, static_cast<int>(level.size()),
                 level.data(), static_cast<int>(record.length), record.text,
                 record.truncated ? " [truncated]" : "");
    ++n;
  }
  return n;
}

void Log::set_min_level(LogLevel level) noexcept {
  state_->min_level.store(static_cast<std::uint8_t>(level), std::memory_order_relaxed);
}
std::size_t Log::capacity() const noexcept {
  return state_->mask + 1;
}
std::uint64_t Log::written() const noexcept {
  return state_->written.load(std::memory_order_relaxed);
}
std::uint64_t Log::dropped() const noexcept {
  return state_->dropped.load(std::memory_order_relaxed);
}

}  // namespace lfr
