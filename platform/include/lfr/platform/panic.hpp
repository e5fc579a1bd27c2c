#pragma once
// Contract violations (a bug in the caller, not a runtime condition) go to one replaceable
// handler. Runtime conditions are errors as values (expected.hpp); this is for the rest.

namespace lfr {

struct PanicInfo {
  const char* expression;  // the violated condition, as written
  const char* message;     // why it matters
  const char* file;
  int line;
};

// A handler may log, abort, or (in tests) throw; if it returns, panic() aborts anyway.
using PanicHandler = void (*)(const PanicInfo&);

// Installs `handler` (nullptr restores the default, which prints to stderr and aborts) and
// returns the previous one. Thread-safe.
PanicHandler set_panic_handler(PanicHandler handler) noexcept;

[[noreturn]] void panic(const PanicInfo& info);

}  // namespace lfr

#define LFR_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0)  \
               : ::lfr::panic(::lfr::PanicInfo{#condition, message, __FILE__, __LINE__}))
