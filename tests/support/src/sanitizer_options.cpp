// Default sanitizer options for every test binary (the runtimes look these functions up at
// start; ASAN_OPTIONS & co. in the environment still override them). Any report fails the
// test: ASan halts on the first error and treats leaks as errors, UBSan does not recover
// (-fno-sanitize-recover=all), TSan halts on the first race.
#include <sanitizer/common_interface_defs.h>

extern "C" {

// NOLINTBEGIN(bugprone-reserved-identifier): names fixed by the sanitizer runtimes.
const char* __asan_default_options();
const char* __asan_default_options() {
  // detect_stack_use_after_return is left off: its fake stacks break death tests (clone()).
  return "halt_on_error=1:detect_leaks=1:"
         "check_initialization_order=1:strict_init_order=1";
}
const char* __ubsan_default_options();
const char* __ubsan_default_options() {
  return "halt_on_error=1:print_stacktrace=1";
}
const char* __tsan_default_options();
const char* __tsan_default_options() {
  return "halt_on_error=1:second_deadlock_stack=1";
}
// NOLINTEND(bugprone-reserved-identifier)

}  // extern "C"
