# lfr render and lfr bench render on both backends: GLES (llvmpipe in CI) renders the view
# the CPU renders, and where there is no EGL display (or no GLES in the build) --backend gles
# says so and renders on the CPU rather than failing.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODEL}")
lfr_run(acquired acquire --model "${MODEL}" --cameras 162 --res 64 --out "${OUT}.lf")
lfr_run(cpu render --lf "${OUT}.lf" --size 96x80 --backend cpu --out "${OUT}_cpu.png" --json)
lfr_run(gles render --lf "${OUT}.lf" --size 96x80 --backend gles --out "${OUT}_gles.png" --json)
lfr_expect_json_keys("lfr render --backend gles" "${gles}" backend gl fallback covered_pixels)
string(JSON backend GET "${gles}" backend)
if(GLES AND DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true" AND NOT backend STREQUAL "gles")
  message(FATAL_ERROR "lfr render --backend gles did not render on GLES in CI: ${gles}")
endif()
string(JSON a GET "${cpu}" covered_pixels)
string(JSON b GET "${gles}" covered_pixels)
math(EXPR diff "${a} - ${b}")
if(diff LESS 0)
  math(EXPR diff "0 - ${diff}")
endif()
math(EXPR allowed "${a} / 100 + 1")
if(a LESS 500 OR diff GREATER allowed)
  message(FATAL_ERROR "lfr render: the backends cover ${a} and ${b} pixels")
endif()

lfr_run(bench bench render --lf "${OUT}.lf" --size 48x48 --backend gles --views 200 --batch 4
        --json)
lfr_expect_json_keys("lfr bench render --backend gles" "${bench}" backend gl fallback fps batch)
message(STATUS "${bench}")

# No EGL display at all: libglvnd finds no vendor library.
set(ENV{__EGL_VENDOR_LIBRARY_FILENAMES} "/nonexistent/egl_vendor.json")
set(ENV{__EGL_VENDOR_LIBRARY_DIRS} "/nonexistent")
lfr_run(fallback render --lf "${OUT}.lf" --size 96x80 --backend gles --out "${OUT}_fb.png" --json)
string(JSON backend GET "${fallback}" backend)
string(JSON covered GET "${fallback}" covered_pixels)
if(NOT backend STREQUAL "cpu" OR NOT covered EQUAL a
   OR NOT fallback_stderr MATCHES "GLES unavailable .*rendering on the CPU")
  message(FATAL_ERROR "lfr render --backend gles without EGL: ${fallback}\n${fallback_stderr}")
endif()
