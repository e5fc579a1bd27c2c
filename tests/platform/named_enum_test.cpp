// The named-enum mechanism itself, on an enum of its own with numbers that are not bytes,
// and platform's error list.
#include "lfr/platform/named_enum.hpp"

#include <gtest/gtest.h>

#include "lfr/platform/error.hpp"
#include "lfr/testing/named_enum_checks.hpp"

namespace sample {
#define SAMPLE_FRUITS(X)           \
  X(apple, "a red or green fruit") \
  X(banana, "a long yellow fruit") \
  X(cherry, "a small stone fruit")
LFR_DECLARE_NAMED_ENUM(Fruit, std::uint32_t, SAMPLE_FRUITS);
LFR_DEFINE_NAMED_ENUM(Fruit, SAMPLE_FRUITS)
}  // namespace sample

static_assert(lfr::NamedEnum<sample::Fruit>);
static_assert(lfr::NamedEnum<lfr::Error>);
static_assert(!lfr::NamedEnum<int>);
static_assert(std::is_same_v<std::underlying_type_t<sample::Fruit>, std::uint32_t>);
static_assert(lfr::all_values<sample::Fruit>().size() == 3);
static_assert(lfr::from_value<sample::Fruit>(2u) == sample::Fruit::cherry);
static_assert(!lfr::from_value<sample::Fruit>(3u).has_value());

TEST(NamedEnum, GivesNamesDescriptionsEveryValueAndParsing) {
  lfr::testing::expect_complete_named_enum<sample::Fruit>();
  EXPECT_EQ(name(sample::Fruit::banana), "banana");
  EXPECT_EQ(message(sample::Fruit::cherry), "a small stone fruit");
  EXPECT_EQ(lfr::from_name<sample::Fruit>("apple"), sample::Fruit::apple);
  EXPECT_FALSE(lfr::from_name<sample::Fruit>("Apple").has_value()) << "names are exact";
  EXPECT_FALSE(lfr::from_name<sample::Fruit>("apple ").has_value());
  EXPECT_EQ(lfr::joined_names<sample::Fruit>(), "apple, banana, cherry");
  EXPECT_EQ(lfr::joined_names<sample::Fruit>(" or "), "apple or banana or cherry");
}

TEST(PlatformError, EveryValueHasItsOwnNameAndMessage) {
  lfr::testing::expect_complete_named_enum<lfr::Error>();
  EXPECT_EQ(lfr::name(lfr::Error::capacity_exceeded), "capacity_exceeded");
}
