cmake_minimum_required(VERSION 3.25)

project(lfr
  VERSION 0.1.0
  DESCRIPTION "Real-time object classification and 6-DoF pose estimation from spherical RGBz light fields"
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Static archives are what a vehicle module links; PIC keeps them usable inside a consumer's shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(LfrCompilerCache)
include(LfrLinker)
include(GNUInstallDirs)
include(LfrWarnings)
include(LfrSanitizers)
include(LfrOptionalParts)
include(LfrRoom)

option(LFR_BUILD_TESTS "Build the unit tests" ON)
# Unity builds (several sources compiled as one translation unit) where compiling costs most:
# the test executables (GoogleTest's headers take longer than most tests), and in the
# sanitizer, cross and minimal presets the offline tools (LFR_UNITY_TOOLS, in tools/). Never
# the rooms: a static archive of unity objects makes a consumer that needs one function link
# everything its batch uses (seen: EGL and GLES for a program that renders nothing), and
# release's per-file compile commands are what clang-tidy reads.
option(LFR_UNITY_TESTS "Compile each test executable's sources as unity translation units" ON)
# The fuzz preset: clang, libFuzzer instrumentation everywhere, fuzz targets instead of tests.
option(LFR_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(LFR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "lfr: LFR_FUZZ needs clang (libFuzzer); use the fuzz preset")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
  add_link_options(-fsanitize=address,undefined)
endif()

# What was compiled in, for library users (installed header) and for `lfr --version`.
configure_file(cmake/build_config.hpp.in
  "${PROJECT_BINARY_DIR}/generated/include/lfr/platform/build_config.hpp" @ONLY)

# GLM (header-only) is the vector maths of the light-field and recognition rooms.
find_package(glm CONFIG REQUIRED)

add_subdirectory(platform)
add_subdirectory(hal)
add_subdirectory(lf)
add_subdirectory(recog)
if(LFR_WITH_TOOLS)
  add_subdirectory(tools)
endif()

# Micro-benchmarks where Google Benchmark is available for the target; sanitizer builds
# would only measure the sanitizers.
find_package(benchmark QUIET CONFIG)
if(benchmark_FOUND AND NOT LFR_SANITIZE AND NOT LFR_FUZZ)
  add_subdirectory(bench)
  message(STATUS "lfr: benchmarks: built (Google Benchmark ${benchmark_VERSION})")
else()
  message(STATUS "lfr: benchmarks: not built (Google Benchmark not found, or a sanitizer or fuzz build)")
endif()

if(LFR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LFR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

include(LfrInstall)
