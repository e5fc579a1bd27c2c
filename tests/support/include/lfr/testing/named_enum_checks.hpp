#pragma once
// Shared checks for an enum declared with LFR_DECLARE_NAMED_ENUM (platform/named_enum.hpp):
// the list holds every value in declaration order, each with a distinct identifier and a
// distinct, non-empty description, and the generic parsing finds each one and nothing else.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>

#include "lfr/platform/named_enum.hpp"

namespace lfr::testing {

template <NamedEnum E>
void expect_complete_named_enum(std::size_t min_message = 10) {
  const auto all = all_values<E>();
  ASSERT_FALSE(all.empty());
  std::set<std::string> names;
  std::set<std::string> messages;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const E e = all[i];
    EXPECT_EQ(static_cast<std::size_t>(e), i) << "values are numbered in list order";
    const std::string n(name(e));
    const std::string m(message(e));
    EXPECT_FALSE(n.empty());
    EXPECT_NE(n, "unknown");
    EXPECT_GE(m.size(), min_message) << n << ": a description should say what it means";
    EXPECT_TRUE(names.insert(n).second) << "duplicate name " << n;
    EXPECT_TRUE(messages.insert(m).second) << "duplicate message for " << n;
    EXPECT_EQ(from_name<E>(n), e);
    EXPECT_EQ(from_value<E>(static_cast<std::underlying_type_t<E>>(e)), e);
    EXPECT_NE(joined_names<E>().find(n), std::string::npos);
  }
  const auto outside = static_cast<std::underlying_type_t<E>>(all.size());
  EXPECT_FALSE(from_value<E>(outside).has_value());
  EXPECT_EQ(name(static_cast<E>(outside)), "unknown");
  EXPECT_EQ(message(static_cast<E>(outside)), "(a value outside the list)");
  EXPECT_FALSE(from_name<E>("").has_value());
  EXPECT_FALSE(from_name<E>("unknown").has_value());
}

}  // namespace lfr::testing
