#include "lfr/platform/thread_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace lfr {
namespace {

constexpr std::size_t kMaxThreadName = 15;  // TASK_COMM_LEN - 1

// glibc 2.36 does not declare sched_setattr; the kernel ABI is stable (linux/sched/types.h).
struct SchedAttr {
  std::uint32_t size;
  std::uint32_t sched_policy;
  std::uint64_t sched_flags;
  std::int32_t sched_nice;
  std::uint32_t sched_priority;
  std::uint64_t sched_runtime;
  std::uint64_t sched_deadline;
  std::uint64_t sched_period;
};
constexpr std::uint32_t kSchedDeadline = 6;

SetupItem applied() noexcept {
  return {SetupOutcome::applied, 0};
}
SetupItem refused(int error) noexcept {
  return {SetupOutcome::refused, error};
}

SetupItem set_name(std::string_view name) noexcept {
  if (name.empty()) {
    return {};
  }
  if (name.size() > kMaxThreadName) {
    return refused(ERANGE);
  }
  char buffer[kMaxThreadName + 1] = {};
  std::memcpy(buffer, name.data(), name.size());
  const int rc = pthread_setname_np(pthread_self(), buffer);
  return rc == 0 ? applied() : refused(rc);
}

SetupItem set_affinity(std::span<const int> cpus) noexcept {
  if (cpus.empty()) {
    return {};
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  for (const int cpu : cpus) {
    if (cpu < 0 || cpu >= CPU_SETSIZE) {
      return refused(EINVAL);
    }
    CPU_SET(static_cast<std::size_t>(cpu), &set);
  }
  const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  return rc == 0 ? applied() : refused(rc);
}

SetupItem set_priority_class(int policy, int priority) noexcept {
  if (priority < sched_get_priority_min(policy) || priority > sched_get_priority_max(policy)) {
    return refused(EINVAL);
  }
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), policy, &param);
  return rc == 0 ? applied() : refused(rc);
}

SetupItem set_deadline_class(const DeadlineParams& p) noexcept {
  const auto runtime = p.runtime.count();
  const auto deadline = p.deadline.count();
  const auto period = p.period.count();
  if (runtime <= 0 || runtime > deadline || deadline > period) {
    return refused(EINVAL);
  }
  SchedAttr attr{};
  attr.size = sizeof(attr);
  attr.sched_policy = kSchedDeadline;
  attr.sched_runtime = static_cast<std::uint64_t>(runtime);
  attr.sched_deadline = static_cast<std::uint64_t>(deadline);
  attr.sched_period = static_cast<std::uint64_t>(period);
  // pid 0 = the calling thread.
  const long rc = syscall(SYS_sched_setattr, 0, &attr, 0U);
  return rc == 0 ? applied() : refused(errno);
}

SetupItem set_scheduling(const ThreadConfig& config) noexcept {
  switch (config.policy) {
    case SchedPolicy::normal:
      return {};
    case SchedPolicy::fifo:
      return set_priority_class(SCHED_FIFO, config.priority);
    case SchedPolicy::round_robin:
      return set_priority_class(SCHED_RR, config.priority);
    case SchedPolicy::deadline:
      return set_deadline_class(config.deadline);
  }
  return refused(EINVAL);
}

SetupItem lock_memory(bool requested) noexcept {
  if (!requested) {
    return {};
  }
  return mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? applied() : refused(errno);
}

void describe_item(std::string& out, std::string_view what, const SetupItem& item) {
  if (item.outcome == SetupOutcome::not_requested) {
    return;
  }
  out.append(what);
  if (item.outcome == SetupOutcome::applied) {
    out.append(": applied\n");
  } else {
    out.append(": refused (");
    out.append(std::error_code(item.error, std::generic_category()).message());
    out.append(")\n");
  }
}

}  // namespace

bool ThreadSetupReport::all_applied() const noexcept {
  for (const SetupItem* item : {&name, &affinity, &scheduling, &memory_lock}) {
    if (item->outcome == SetupOutcome::refused) {
      return false;
    }
  }
  return true;
}

std::string ThreadSetupReport::describe() const {
  std::string out;
  describe_item(out, "name", name);
  describe_item(out, "affinity", affinity);
  describe_item(out, "scheduling", scheduling);
  describe_item(out, "memory lock", memory_lock);
  return out;
}

ThreadSetupReport setup_current_thread(const ThreadConfig& config) noexcept {
  ThreadSetupReport report;
  report.name = set_name(config.name);
  report.affinity = set_affinity(config.cpus);
  report.scheduling = set_scheduling(config);
  report.memory_lock = lock_memory(config.lock_memory);
  return report;
}

}  // namespace lfr
