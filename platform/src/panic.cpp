#include "lfr/platform/panic.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace lfr {
namespace {

void default_panic_handler(const PanicInfo& info) {
  std::fprintf(stderr, "lfr: contract violated at %s:%d: %s (%s)\n", info.file, info.line,
               info.message, info.expression);
  std::fflush(stderr);
  std::abort();
}

std::atomic<PanicHandler> g_handler{&default_panic_handler};

}  // namespace

PanicHandler set_panic_handler(PanicHandler handler) noexcept {
  return g_handler.exchange(handler != nullptr ? handler : &default_panic_handler);
}

void panic(const PanicInfo& info) {
  g_handler.load()(info);
  // A handler that returns has not dealt with the violation; stopping is the only safe move.
  std::abort();
}

}  // namespace lfr
