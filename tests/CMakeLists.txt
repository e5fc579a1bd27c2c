# GoogleTest is built from source (Debian's googletest package) so that it is compiled for
# the target (aarch64 under qemu) and with the same sanitizers as the code under test.
set(LFR_GOOGLETEST_SOURCE_DIR /usr/src/googletest CACHE PATH "GoogleTest source tree")
if(NOT EXISTS "${LFR_GOOGLETEST_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "lfr: GoogleTest sources not found at ${LFR_GOOGLETEST_SOURCE_DIR}; "
    "install Debian's googletest package (./lfr.sh deps) or set LFR_GOOGLETEST_SOURCE_DIR.")
endif()
set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
add_subdirectory(${LFR_GOOGLETEST_SOURCE_DIR} ${PROJECT_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
include(GoogleTest)

# Test-only support: the allocation guard (an OBJECT library, so that its allocator
# replacements are always linked in), the panic catcher, and default sanitizer options.
add_library(lfr_alloc_guard OBJECT support/src/allocation_guard.cpp)
add_library(lfr::alloc_guard ALIAS lfr_alloc_guard)
target_include_directories(lfr_alloc_guard PUBLIC support/include)
target_compile_features(lfr_alloc_guard PUBLIC cxx_std_20)
lfr_target_warnings(lfr_alloc_guard RELAXED)

add_library(lfr_sanitizer_options OBJECT support/src/sanitizer_options.cpp)
lfr_target_warnings(lfr_sanitizer_options RELAXED)
if(LFR_SANITIZE)
  # The sanitizer runtimes are shared libraries: they look these functions up in the
  # executable's dynamic symbol table, where a plain link does not put them.
  target_link_options(lfr_sanitizer_options INTERFACE
    "LINKER:--export-dynamic-symbol=__asan_default_options"
    "LINKER:--export-dynamic-symbol=__ubsan_default_options"
    "LINKER:--export-dynamic-symbol=__tsan_default_options"
    "LINKER:--export-dynamic-symbol=__tsan_default_suppressions")
endif()

add_library(lfr_test_support INTERFACE)
target_include_directories(lfr_test_support INTERFACE support/include)
target_link_libraries(lfr_test_support INTERFACE
  lfr::platform GTest::gtest GTest::gmock GTest::gtest_main)

# The emulator (qemu in a cross build) as one string, for tests driven by cmake -P scripts.
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " LFR_EMULATOR)
else()
  set(LFR_EMULATOR "")
endif()

# lfr_add_test(<name> SOURCES ... LIBS ... [LABEL <room>] [PROPERTIES <ctest property> <value> ...])
function(lfr_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  # The options object directly: CMake adds an object library's objects only to targets
  # that link it themselves, not through an interface library.
  target_link_libraries(${name} PRIVATE lfr_sanitizer_options lfr_test_support ${ARG_LIBS})
  lfr_target_warnings(${name} RELAXED)
  if(LFR_UNITY_TESTS)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
  # Sanitizer options come from support/src/sanitizer_options.cpp, built into every test,
  # so a test binary behaves the same under ctest and when run by hand.
  # PRE_TEST: listing the tests runs the binary, which for a cross build needs qemu, so do
  # it when ctest runs rather than at build time.
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABEL}" ${ARG_PROPERTIES})
endfunction()

# In a sanitizer build, prove that the sanitizers are live and that a report fails a test.
if(LFR_SANITIZE)
  add_executable(lfr_sanitizer_canary support/src/sanitizer_canary.cpp)
  target_link_libraries(lfr_sanitizer_canary PRIVATE lfr_sanitizer_options Threads::Threads)
  # Parallel lists: the broken mode to run, and the report it must produce.
  set(modes "")
  set(reports "")
  if(LFR_SANITIZE MATCHES "address")
    # Optimised builds may let UBSan's object-size check see the overflow first: either
    # report will do, as long as there is one.
    list(APPEND modes heap-overflow leak)
    list(APPEND reports "(AddressSanitizer: heap-buffer-overflow|insufficient space for an object)"
                        "LeakSanitizer: detected memory leaks")
  endif()
  if(LFR_SANITIZE MATCHES "undefined")
    list(APPEND modes signed-overflow)
    list(APPEND reports "runtime error: signed integer overflow")
  endif()
  if(LFR_SANITIZE MATCHES "thread")
    list(APPEND modes data-race)
    list(APPEND reports "ThreadSanitizer: data race")
  endif()
  foreach(mode report IN ZIP_LISTS modes reports)
    add_test(NAME sanitizer_catches_${mode}
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:lfr_sanitizer_canary> -DARGS=${mode}
              -DEXPECT_RC=nonzero "-DEXPECT_REGEX=${report}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_run.cmake)
    set_tests_properties(sanitizer_catches_${mode} PROPERTIES LABELS sanitizer)
  endforeach()
endif()

add_subdirectory(platform)
add_subdirectory(hal)
add_subdirectory(lf)
add_subdirectory(recog)
add_subdirectory(consumer)
add_subdirectory(build)
if(LFR_WITH_TOOLS)
  add_subdirectory(tools)
endif()
