# Whole-build sanitizers (the asan and tsan presets set LFR_SANITIZE). Everything, GoogleTest
# included, is instrumented so that reports point at real lines.
set(LFR_SANITIZE "" CACHE STRING "Sanitizers for the whole build: empty, 'address,undefined' or 'thread'")

set(LFR_TEST_ENVIRONMENT "")
if(LFR_SANITIZE)
  add_compile_options(-fsanitize=${LFR_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${LFR_SANITIZE})
  # Any report fails the test: ASan and TSan halt with a non-zero status, UBSan does not
  # recover (-fno-sanitize-recover=all), and leaks are errors.
  list(APPEND LFR_TEST_ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:check_initialization_order=1:strict_init_order=1"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1"
    "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=${PROJECT_SOURCE_DIR}/tests/support/tsan.supp")
  message(STATUS "lfr: sanitizers: ${LFR_SANITIZE}")
endif()
