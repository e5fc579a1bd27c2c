# lfr eval sift on the shared reference images: the JSON the issue promises, Lowe's box
# keypoints found again (target >= 80 %), and ours side by side with OpenCV's through the
# same matcher and verification. Figures are in bench/RESULTS.md; the bounds here are the
# targets where they are met and regression guards a little below the figures otherwise.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${DIR}/box.sift")
lfr_run(out eval sift --dir "${DIR}" --png "${WORK}" --json)
lfr_expect_json_keys("lfr eval sift" "${out}" lowe_box graf13 box_scene roofs)
string(JSON recall GET "${out}" lowe_box recall)
string(JSON precision GET "${out}" lowe_box precision)
string(JSON ours_score GET "${out}" graf13 ours matching_score)
string(JSON ours_rep GET "${out}" graf13 ours repeatability)
string(JSON cv_score GET "${out}" graf13 opencv matching_score)
string(JSON up_inliers GET "${out}" box_scene ours_upsampled_inliers)
string(JSON ours_inliers GET "${out}" box_scene ours_inliers)
string(JSON cv_inliers GET "${out}" box_scene opencv_inliers)
string(JSON roofs GET "${out}" roofs ours_upsampled_inliers)
message(STATUS "Lowe recall ${recall} precision ${precision}; graf13 score ${ours_score} "
               "(OpenCV ${cv_score}); box inliers ${ours_inliers} / ${up_inliers} "
               "(OpenCV ${cv_inliers}); roofs ${roofs}")
if(recall LESS 0.8 OR precision LESS 0.8)
  message(FATAL_ERROR "Lowe's box keypoints: recall ${recall}, precision ${precision}")
endif()
if(ours_score LESS cv_score OR ours_rep LESS 0.3)
  message(FATAL_ERROR "graf1 -> graf3: our matching score ${ours_score} below OpenCV's ${cv_score}")
endif()
math(EXPR floor "${cv_inliers} * 8 / 10")
if(up_inliers LESS floor OR ours_inliers LESS 20 OR roofs LESS 200)
  message(FATAL_ERROR "verified inliers: box ${ours_inliers} / ${up_inliers} (OpenCV "
                      "${cv_inliers}), roofs ${roofs}")
endif()
foreach(picture box_scene_ours box_scene_opencv roofs_ours_upsampled)
  if(NOT EXISTS "${WORK}/${picture}.png")
    message(FATAL_ERROR "--png wrote no ${picture}.png")
  endif()
endforeach()
