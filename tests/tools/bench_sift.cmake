# lfr bench sift: both implementations run on the same image and the JSON has every figure
# the issue asks for. No timing is asserted (benchmarks are not tests).
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${IMAGE}")
foreach(flag "" "--upsample")
  lfr_run(out bench sift --image "${IMAGE}" --size 128x128
          --runs 5 ${flag} --json)
  lfr_expect_json_keys("lfr bench sift" "${out}" size ours_ms opencv_ms ratio ours_keypoints
                       opencv_keypoints cpu)
  string(JSON size GET "${out}" size)
  string(JSON kp GET "${out}" ours_keypoints)
  if(NOT size STREQUAL "128x128" OR kp LESS 10)
    message(FATAL_ERROR "bench sift: size ${size}, ${kp} keypoints")
  endif()
endforeach()
