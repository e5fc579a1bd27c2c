#pragma once
// Turns lfr contract violations into exceptions for the lifetime of a scope, so a test can
// assert that misuse is caught (EXPECT_PANIC) without killing the test process.

#include <stdexcept>
#include <string>

#include "lfr/platform/panic.hpp"

namespace lfr::testing {

class PanicError : public std::runtime_error {
 public:
  explicit PanicError(const PanicInfo& info)
      : std::runtime_error(std::string(info.message) + " (" + info.expression + ")") {}
};

class ScopedPanicCatcher {
 public:
  ScopedPanicCatcher() noexcept : previous_(set_panic_handler(&throw_panic)) {}
  ~ScopedPanicCatcher() { set_panic_handler(previous_); }
  ScopedPanicCatcher(const ScopedPanicCatcher&) = delete;
  ScopedPanicCatcher& operator=(const ScopedPanicCatcher&) = delete;

 private:
  static void throw_panic(const PanicInfo& info) { throw PanicError(info); }
  PanicHandler previous_;
};

}  // namespace lfr::testing

#define EXPECT_PANIC(statement)                          \
  do {                                                   \
    ::lfr::testing::ScopedPanicCatcher lfr_catcher_;     \
    EXPECT_THROW(statement, ::lfr::testing::PanicError); \
  } while (false)
