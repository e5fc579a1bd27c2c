#include "lfr/platform/expected.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "lfr/platform/error.hpp"
#include "lfr/testing/panic_catcher.hpp"

namespace {

using lfr::Error;
using lfr::expected;
using lfr::unexpected;

expected<int, Error> parse_positive(int v) {
  if (v <= 0) {
    return unexpected(Error::invalid_argument);
  }
  return v;
}

TEST(Expected, HoldsAValue) {
  const auto r = parse_positive(7);
  ASSERT_TRUE(r.has_value());
  EXPECT_TRUE(static_cast<bool>(r));
  EXPECT_EQ(*r, 7);
  EXPECT_EQ(r.value(), 7);
  EXPECT_EQ(r.value_or(3), 7);
}

TEST(Expected, HoldsAnError) {
  const auto r = parse_positive(-1);
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error(), Error::invalid_argument);
  EXPECT_EQ(r.value_or(3), 3);
  EXPECT_EQ(r, unexpected(Error::invalid_argument));
}

TEST(Expected, ValueOnAnErrorIsAContractViolation) {
  const auto r = parse_positive(0);
  EXPECT_PANIC(static_cast<void>(r.value()));
  const auto ok = parse_positive(1);
  EXPECT_PANIC(static_cast<void>(ok.error()));
}

TEST(Expected, VoidSpecialisationCarriesOnlySuccessOrError) {
  expected<void, Error> ok;
  EXPECT_TRUE(ok.has_value());
  expected<void, Error> bad = unexpected(Error::full);
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error(), Error::full);
}

TEST(Expected, WorksWithMoveOnlyValues) {
  expected<std::unique_ptr<int>, Error> r = std::make_unique<int>(42);
  ASSERT_TRUE(r);
  std::unique_ptr<int> taken = std::move(r).value();
  EXPECT_EQ(*taken, 42);
}

TEST(Expected, SameValueAndErrorTypesStayDistinct) {
  expected<int, int> value(5);
  expected<int, int> error(lfr::unexpect, 5);
  EXPECT_TRUE(value.has_value());
  EXPECT_FALSE(error.has_value());
  EXPECT_NE(value, error);
}

TEST(Expected, AndThenChainsAndShortCircuits) {
  auto twice = [](int v) { return parse_positive(v * 2); };
  EXPECT_EQ(parse_positive(2).and_then(twice).value(), 4);
  EXPECT_EQ(parse_positive(-2).and_then(twice).error(), Error::invalid_argument);
  int calls = 0;
  auto counting = [&calls](int v) {
    ++calls;
    return parse_positive(v);
  };
  EXPECT_EQ(parse_positive(-1).and_then(counting).error(), Error::invalid_argument);
  EXPECT_EQ(calls, 0);
}

TEST(Expected, TransformMapsTheValueOnly) {
  const auto r = parse_positive(3).transform([](int v) { return std::to_string(v); });
  static_assert(std::is_same_v<std::remove_cvref_t<decltype(r)>, expected<std::string, Error>>);
  EXPECT_EQ(*r, "3");
  const auto e = parse_positive(-3).transform([](int v) { return v + 1; });
  EXPECT_EQ(e.error(), Error::invalid_argument);
  expected<void, Error> done;
  EXPECT_EQ(done.transform([] { return 9; }).value(), 9);
}

TEST(Expected, OrElseRecoversAndTransformErrorRewritesErrors) {
  const auto recovered = parse_positive(-1).or_else([](Error) { return expected<int, Error>(1); });
  EXPECT_EQ(*recovered, 1);
  const auto as_text =
      parse_positive(-1).transform_error([](Error e) { return std::string(lfr::name(e)); });
  EXPECT_EQ(as_text.error(), "invalid_argument");
  EXPECT_EQ(parse_positive(4).transform_error([](Error) { return 0; }).value(), 4);
}

TEST(Expected, ArrowReachesMembers) {
  expected<std::string, Error> r = std::string("abc");
  EXPECT_EQ(r->size(), 3u);
}

}  // namespace
