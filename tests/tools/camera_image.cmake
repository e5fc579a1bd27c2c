# lfr camera --simulate --image: the simulated camera shows a real picture (cropped to the
# camera's size), every delivered frame is that picture byte for byte, and --save writes the
# last one as a PNG of the camera's size.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${IMAGE}")
file(REMOVE "${OUT}")
foreach(format rgb8 mono8 bayer_rg8)
  lfr_run(out camera --simulate --image "${IMAGE}" --size 320x240 --format ${format} --frames 20
          --save "${OUT}" --json)
  string(JSON popped GET "${out}" popped)
  string(JSON intact GET "${out}" intact)
  string(JSON conserved GET "${out}" conserved)
  if(NOT conserved OR popped LESS 15 OR NOT popped EQUAL intact)
    message(FATAL_ERROR "lfr camera --image (${format}): ${out}")
  endif()
  if(NOT EXISTS "${OUT}")
    message(FATAL_ERROR "lfr camera --save wrote nothing for ${format}")
  endif()
  file(READ "${OUT}" header LIMIT 24 HEX)
  # PNG signature, then IHDR with width 320 (0x140) and height 240 (0xf0).
  if(NOT header MATCHES "^89504e470d0a1a0a0000000d49484452000001400000" OR
     NOT header MATCHES "000000f0$")
    message(FATAL_ERROR "lfr camera --save (${format}): not a 320x240 PNG: ${header}")
  endif()
  file(REMOVE "${OUT}")
endforeach()
