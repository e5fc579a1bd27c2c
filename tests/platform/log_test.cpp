#include "lfr/platform/log.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <thread>

#include "lfr/platform/simulated_clock.hpp"

namespace {

using namespace std::chrono_literals;
using lfr::Log;
using lfr::LogLevel;
using lfr::LogRecord;
using lfr::SimulatedClock;

TEST(Log, CapacityMustBeAPowerOfTwo) {
  SimulatedClock clock;
  EXPECT_EQ(Log::create(clock, 0).error(), lfr::Error::invalid_argument);
  EXPECT_EQ(Log::create(clock, 12).error(), lfr::Error::invalid_argument);
  EXPECT_EQ(Log::create(clock, 16).value().capacity(), 16u);
}

TEST(Log, NewlyCreatedLogHasNothingToTake) {
  SimulatedClock clock;
  auto log = Log::create(clock, 4).value();
  LogRecord r;
  EXPECT_FALSE(log.take(r));
}

TEST(Log, RecordsCarryTimeLevelAndFormattedText) {
  SimulatedClock clock(lfr::from_ns(1'500'000'000));
  auto log = Log::create(clock, 8).value();
  ASSERT_TRUE(log.write(LogLevel::warning, "frame %d dropped: %s", 17, "sequence gap"));
  ASSERT_TRUE(clock.advance(1ms));
  ASSERT_TRUE(log.write_text(LogLevel::info, "second"));
  LogRecord r;
  ASSERT_TRUE(log.take(r));
  EXPECT_EQ(r.message(), "frame 17 dropped: sequence gap");
  EXPECT_EQ(r.level, LogLevel::warning);
  EXPECT_EQ(lfr::to_ns(r.time), 1'500'000'000);
  ASSERT_TRUE(log.take(r));
  EXPECT_EQ(r.message(), "second");
  EXPECT_EQ(lfr::to_ns(r.time), 1'501'000'000);
  EXPECT_FALSE(log.take(r));
}

TEST(Log, FullRingDropsAndCountsInsteadOfBlocking) {
  SimulatedClock clock;
  auto log = Log::create(clock, 4).value();
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(log.write(LogLevel::info, "m%d", i));
  }
  EXPECT_FALSE(log.write(LogLevel::error, "lost"));
  EXPECT_EQ(log.dropped(), 1u);
  EXPECT_EQ(log.written(), 4u);
  LogRecord r;
  ASSERT_TRUE(log.take(r));
  EXPECT_EQ(r.message(), "m0");
  EXPECT_TRUE(log.write(LogLevel::info, "m4")) << "a freed cell is writable again";
}

TEST(Log, WrapsAroundManyTimes) {
  SimulatedClock clock;
  auto log = Log::create(clock, 4).value();
  LogRecord r;
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(log.write(LogLevel::info, "%d", i));
    if (i % 3 == 2) {
      while (log.take(r)) {
      }
    }
  }
  EXPECT_EQ(log.dropped(), 0u);
}

TEST(Log, LongMessagesAreTruncatedAndMarked) {
  SimulatedClock clock;
  auto log = Log::create(clock, 2).value();
  const std::string long_text(500, 'x');
  ASSERT_TRUE(log.write_text(LogLevel::info, long_text));
  ASSERT_TRUE(log.write(LogLevel::info, "%s", long_text.c_str()));
  LogRecord r;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(log.take(r));
    EXPECT_TRUE(r.truncated);
    EXPECT_EQ(r.message().size(), lfr::kLogMessageCapacity - 1);
  }
}

TEST(Log, MessagesBelowTheMinimumLevelAreSkipped) {
  SimulatedClock clock;
  auto log = Log::create(clock, 4).value();
  log.set_min_level(LogLevel::warning);
  EXPECT_FALSE(log.write(LogLevel::debug, "noise"));
  EXPECT_TRUE(log.write(LogLevel::error, "kept"));
  EXPECT_EQ(log.dropped(), 0u) << "filtering is not dropping";
}

TEST(Log, DrainWritesReadableLines) {
  SimulatedClock clock(lfr::from_ns(2'000'000'000));
  auto log = Log::create(clock, 4).value();
  ASSERT_TRUE(log.write(LogLevel::error, "camera %s lost", "rgb0"));
  char buffer[256] = {};
  std::FILE* f = fmemopen(buffer, sizeof(buffer), "w");
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(log.drain_to(f), 1u);
  std::fclose(f);
  EXPECT_STREQ(buffer, "[    2.000000] ERROR camera rgb0 lost\n");
}

// Several writers, one drainer, a small ring: every message is either taken exactly once or
// counted as dropped. Run under the tsan preset as well.
TEST(Log, ConcurrentWritersAndDrainerAccountForEveryMessage) {
  SimulatedClock clock;
  auto log = Log::create(clock, 64).value();
  constexpr int kWriters = 3;
  constexpr int kPerWriter = 20000;
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    writers.emplace_back([&log, w] {
      for (int i = 0; i < kPerWriter; ++i) {
        log.write(LogLevel::info, "%d %d", w, i);  // a full ring drops it, and counts
      }
    });
  }
  std::set<std::pair<int, int>> seen;
  bool duplicates = false;
  LogRecord r;
  auto take_all = [&] {
    while (log.take(r)) {
      int w = -1;
      int i = -1;
      std::sscanf(r.text, "%d %d", &w, &i);
      duplicates = duplicates || !seen.insert({w, i}).second;
    }
  };
  for (int spins = 0; spins < 1000000 && log.written() + log.dropped() < kWriters * kPerWriter;
       ++spins) {
    take_all();
  }
  for (auto& t : writers) {
    t.join();
  }
  take_all();
  EXPECT_FALSE(duplicates);
  EXPECT_EQ(seen.size() + log.dropped(), static_cast<std::size_t>(kWriters * kPerWriter));
  EXPECT_EQ(seen.size(), log.written());
}

}  // namespace
