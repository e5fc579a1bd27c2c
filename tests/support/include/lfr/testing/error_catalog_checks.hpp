#pragma once
// Shared checks for a room's error enum (see platform/error_enum.hpp): every value has a
// distinct identifier and a distinct, non-empty message.

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace lfr::testing {

template <class Errors>
void expect_complete_error_catalog(const Errors& all) {
  ASSERT_FALSE(all.empty());
  std::set<std::string> names;
  std::set<std::string> messages;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const auto e = all[i];
    EXPECT_EQ(static_cast<std::size_t>(e), i) << "values are listed in declaration order";
    const std::string n(name(e));
    const std::string m(message(e));
    EXPECT_FALSE(n.empty());
    EXPECT_NE(n, "unknown");
    EXPECT_GE(m.size(), 10u) << n << ": a message should say what went wrong";
    EXPECT_TRUE(names.insert(n).second) << "duplicate name " << n;
    EXPECT_TRUE(messages.insert(m).second) << "duplicate message for " << n;
  }
  using Enum = std::remove_cvref_t<decltype(all[0])>;
  EXPECT_EQ(message(static_cast<Enum>(all.size())), "unknown error");
}

}  // namespace lfr::testing
