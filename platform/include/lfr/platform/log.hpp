#pragma once
// Log: real-time threads write fixed-size records into a ring sized at create(); a
// non-real-time thread drains it to a file or elsewhere. Writing never blocks and never
// allocates: a full ring drops the message and counts it. Any number of writer threads,
// one drainer (a bounded MPSC queue with a sequence number per cell, after D. Vyukov).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string_view>

#include "lfr/platform/clock.hpp"
#include "lfr/platform/error.hpp"
#include "lfr/platform/expected.hpp"

namespace lfr {

enum class LogLevel : std::uint8_t { debug, info, warning, error };

[[nodiscard]] std::string_view level_name(LogLevel level) noexcept;

inline constexpr std::size_t kLogMessageCapacity = 112;  // longer messages are truncated

struct LogRecord {
  Timestamp time{};
  LogLevel level = LogLevel::info;
  bool truncated = false;
  std::uint16_t length = 0;
  char text[kLogMessageCapacity] = {};

  [[nodiscard]] std::string_view message() const noexcept { return {text, length}; }
};

class Log {
 public:
  // `capacity` records, a power of two; the clock stamps every record and must outlive the log.
  static expected<Log, Error> create(const Clock& clock, std::size_t capacity);

  Log(Log&&) noexcept;
  Log& operator=(Log&&) noexcept;
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;
  ~Log();

  // printf-style; returns false when the record was dropped (ring full or below the level).
  bool write(LogLevel level, const char* format, ...) noexcept
      __attribute__((format(printf, 3, 4)));
  bool write_text(LogLevel level, std::string_view text) noexcept;

  // Drainer side (one thread): takes the oldest record, or returns false when none is ready.
  bool take(LogRecord& out) noexcept;
  // Writes every ready record as "[seconds] LEVEL message" lines; returns how many.
  std::size_t drain_to(std::FILE* file) noexcept;

  void set_min_level(LogLevel level) noexcept;
  [[nodiscard]] std::size_t capacity() const noexcept;
  [[nodiscard]] std::uint64_t written() const noexcept;
  [[nodiscard]] std::uint64_t dropped() const noexcept;

 private:
  struct State;
  explicit Log(std::unique_ptr<State> state) noexcept;
  LogRecord* claim(LogLevel level, std::uint64_t& ticket) noexcept;
  void publish(std::uint64_t ticket) noexcept;

  std::unique_ptr<State> state_;
};

}  // namespace lfr
