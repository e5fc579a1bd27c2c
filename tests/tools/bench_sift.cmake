# lfr bench sift: both implementations run on the same image and the JSON has every figure
# the issue asks for. No timing is asserted (benchmarks are not tests).
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
lfr_require_data("${IMAGE}")
foreach(flag "" "--upsample")
  execute_process(COMMAND ${emulator} "${LFR}" bench sift --image "${IMAGE}" --size 128x128
                          --runs 5 ${flag} --json
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lfr bench sift failed (${rc}):\n${out}\n${err}")
  endif()
  lfr_expect_json_keys("lfr bench sift" "${out}" size ours_ms opencv_ms ratio ours_keypoints
                       opencv_keypoints cpu)
  string(JSON size GET "${out}" size)
  string(JSON kp GET "${out}" ours_keypoints)
  if(NOT size STREQUAL "128x128" OR kp LESS 10)
    message(FATAL_ERROR "bench sift: size ${size}, ${kp} keypoints")
  endif()
endforeach()
