#include "lfr/platform/thread_setup.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <array>
#include <chrono>
#include <cstring>
#include <thread>

// The tests may check the OS directly: they verify what setup_current_thread reports.
namespace {

using namespace std::chrono_literals;
using lfr::SchedPolicy;
using lfr::SetupOutcome;
using lfr::ThreadConfig;

template <class F>
auto on_new_thread(F&& f) {
  decltype(f()) result{};
  std::thread t([&] { result = f(); });
  t.join();
  return result;
}

// What setup_current_thread reported on a fresh thread, and what the OS then says.
struct Observed {
  lfr::ThreadSetupReport report;
  int policy = -1;
  int priority = -1;
};

Observed setup_and_observe(const ThreadConfig& config) {
  return on_new_thread([&config] {
    Observed o;
    o.report = lfr::setup_current_thread(config);
    o.policy = sched_getscheduler(0);
    sched_param param{};
    sched_getparam(0, &param);
    o.priority = param.sched_priority;
    return o;
  });
}

TEST(ThreadSetup, NothingRequestedMeansNothingReported) {
  const auto report = setup_and_observe(ThreadConfig{}).report;
  EXPECT_TRUE(report.all_applied());
  EXPECT_EQ(report.describe(), "");
}

TEST(ThreadSetup, NamesTheThread) {
  const auto name = on_new_thread([] {
    ThreadConfig config;
    config.name = "lfr-recog";
    const auto report = lfr::setup_current_thread(config);
    EXPECT_EQ(report.name.outcome, SetupOutcome::applied);
    std::array<char, 16> buffer{};
    pthread_getname_np(pthread_self(), buffer.data(), buffer.size());
    return std::string(buffer.data());
  });
  EXPECT_EQ(name, "lfr-recog");
}

TEST(ThreadSetup, RefusesANameLongerThanLinuxAllows) {
  ThreadConfig config;
  config.name = "a-name-that-is-far-too-long";
  const auto report = setup_and_observe(config).report;
  EXPECT_EQ(report.name.outcome, SetupOutcome::refused);
  EXPECT_EQ(report.name.error, ERANGE);
  EXPECT_FALSE(report.all_applied());
  EXPECT_NE(report.describe().find("name: refused"), std::string::npos);
}

TEST(ThreadSetup, PinsToTheRequestedCpu) {
  cpu_set_t allowed;
  ASSERT_EQ(sched_getaffinity(0, sizeof(allowed), &allowed), 0);
  int first = -1;
  for (int c = 0; c < CPU_SETSIZE && first < 0; ++c) {
    if (CPU_ISSET(static_cast<std::size_t>(c), &allowed)) {
      first = c;
    }
  }
  ASSERT_GE(first, 0);
  const int cpus[] = {first};
  const int pinned_count = on_new_thread([&] {
    ThreadConfig config;
    config.cpus = cpus;
    const auto report = lfr::setup_current_thread(config);
    EXPECT_EQ(report.affinity.outcome, SetupOutcome::applied);
    cpu_set_t now;
    sched_getaffinity(0, sizeof(now), &now);
    return CPU_ISSET(static_cast<std::size_t>(first), &now) ? CPU_COUNT(&now) : -1;
  });
  EXPECT_EQ(pinned_count, 1);
}

TEST(ThreadSetup, InvalidCpuIsRefusedNotFatal) {
  const int cpus[] = {-3};
  ThreadConfig config;
  config.cpus = cpus;
  const auto report = setup_and_observe(config).report;
  EXPECT_EQ(report.affinity.outcome, SetupOutcome::refused);
  EXPECT_EQ(report.affinity.error, EINVAL);
}

// Whether the system grants SCHED_FIFO depends on privileges; either way the report
// must tell the truth about the thread's actual state.
TEST(ThreadSetup, FifoReportMatchesTheThreadsActualPolicy) {
  ThreadConfig config;
  config.policy = SchedPolicy::fifo;
  config.priority = 10;
  const Observed seen = setup_and_observe(config);
  if (seen.report.scheduling.outcome == SetupOutcome::applied) {
    EXPECT_EQ(seen.policy, SCHED_FIFO);
    EXPECT_EQ(seen.priority, 10);
  } else {
    EXPECT_EQ(seen.report.scheduling.outcome, SetupOutcome::refused);
    EXPECT_NE(seen.report.scheduling.error, 0);
    EXPECT_EQ(seen.policy, SCHED_OTHER);
    EXPECT_NE(seen.report.describe().find("scheduling: refused"), std::string::npos);
  }
}

TEST(ThreadSetup, OutOfRangePriorityIsRefusedBeforeAskingTheSystem) {
  ThreadConfig config;
  config.policy = SchedPolicy::round_robin;
  config.priority = 1000;
  const Observed seen = setup_and_observe(config);
  EXPECT_EQ(seen.report.scheduling.outcome, SetupOutcome::refused);
  EXPECT_EQ(seen.report.scheduling.error, EINVAL);
  EXPECT_EQ(seen.policy, SCHED_OTHER);
}

TEST(ThreadSetup, InconsistentDeadlineParametersAreRefused) {
  ThreadConfig config;
  config.policy = SchedPolicy::deadline;
  config.deadline = {5ms, 2ms, 10ms};  // runtime > deadline
  const Observed seen = setup_and_observe(config);
  EXPECT_EQ(seen.report.scheduling.outcome, SetupOutcome::refused);
  EXPECT_EQ(seen.report.scheduling.error, EINVAL);
}

TEST(ThreadSetup, DeadlineReportMatchesTheThreadsActualPolicy) {
  ThreadConfig config;
  config.policy = SchedPolicy::deadline;
  config.deadline = {1ms, 10ms, 10ms};
  const Observed seen = setup_and_observe(config);
  constexpr int kSchedDeadline = 6;
  if (seen.report.scheduling.outcome == SetupOutcome::applied) {
    EXPECT_EQ(seen.policy, kSchedDeadline);
  } else {
    EXPECT_NE(seen.report.scheduling.error, 0);
    EXPECT_NE(seen.policy, kSchedDeadline);
  }
}

#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
// mlockall affects the whole process, so it runs in a child (a death-test fork). Sanitizers
// reserve terabytes of shadow address space, which must never be locked: not there.
TEST(ThreadSetupDeathTest, MemoryLockReportMatchesTheProcessState) {
  EXPECT_EXIT(
      {
        ThreadConfig config;
        config.lock_memory = true;
        const auto report = lfr::setup_current_thread(config);
        if (report.memory_lock.outcome == SetupOutcome::applied) {
          // Locked memory shows up as VmLck in /proc/self/status.
          std::FILE* f = std::fopen("/proc/self/status", "r");
          char line[256];
          long locked_kb = -1;
          while (f != nullptr && std::fgets(line, sizeof(line), f) != nullptr) {
            if (std::strncmp(line, "VmLck:", 6) == 0) {
              locked_kb = std::strtol(line + 6, nullptr, 10);
            }
          }
          std::exit(locked_kb > 0 ? 0 : 1);
        }
        std::exit(report.memory_lock.error != 0 ? 0 : 2);
      },
      ::testing::ExitedWithCode(0), "");
}
#endif

}  // namespace
