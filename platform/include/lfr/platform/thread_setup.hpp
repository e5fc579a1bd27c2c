#pragma once
// Real-time thread setup: name, CPU affinity, scheduling class (SCHED_FIFO / SCHED_RR /
// SCHED_DEADLINE) and locked memory. A vehicle board grants these; a developer's laptop or
// a container often does not. Either way the thread carries on, and the report says
// exactly what was applied and what the system refused, with the reason.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "lfr/platform/clock.hpp"

namespace lfr {

enum class SchedPolicy : std::uint8_t {
  normal,       // leave the thread in the default time-sharing class
  fifo,         // SCHED_FIFO at `priority` (1..99)
  round_robin,  // SCHED_RR at `priority` (1..99)
  deadline,     // SCHED_DEADLINE with runtime <= deadline <= period
};

struct DeadlineParams {
  Duration runtime{};
  Duration deadline{};
  Duration period{};
};

struct ThreadConfig {
  std::string_view name;      // shown by ps/top; Linux allows at most 15 characters
  std::span<const int> cpus;  // CPUs the thread may run on; empty leaves affinity alone
  SchedPolicy policy = SchedPolicy::normal;
  int priority = 0;           // for fifo and round_robin
  DeadlineParams deadline{};  // for deadline
  bool lock_memory = false;   // mlockall(MCL_CURRENT | MCL_FUTURE): affects the whole process
};

enum class SetupOutcome : std::uint8_t { not_requested, applied, refused };

struct SetupItem {
  SetupOutcome outcome = SetupOutcome::not_requested;
  int error = 0;  // errno value when refused
};

struct ThreadSetupReport {
  SetupItem name;
  SetupItem affinity;
  SetupItem scheduling;
  SetupItem memory_lock;

  // True when nothing requested was refused.
  [[nodiscard]] bool all_applied() const noexcept;
  // One line per requested setting, e.g. "scheduling: refused (Operation not permitted)".
  // Allocates: for the init phase and for logs, not for the real-time path.
  [[nodiscard]] std::string describe() const;
};

// Applies `config` to the calling thread. Never fails as a whole: see the report.
ThreadSetupReport setup_current_thread(const ThreadConfig& config) noexcept;

}  // namespace lfr
