# lfr eval coil on the shared COIL-100 folder: the 12 rows of Table 1 with both protocols,
# the JSON the issue promises, and what the paper claims of forests (they beat single trees).
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${DIR}/obj1__0.png")
foreach(protocol paper heldout)
  lfr_run(out eval coil --dir "${DIR}" --stage prestage
          --method paper --config table1 --protocol ${protocol} --json)
  lfr_expect_json_keys("lfr eval coil" "${out}" method protocol objects rows single_tree_avg
                       forest_avg ms_per_image)
  string(JSON rows LENGTH "${out}" rows)
  string(JSON objects GET "${out}" objects)
  if(NOT rows EQUAL 12 OR objects LESS 80)
    message(FATAL_ERROR "expected 12 rows on at least 80 objects, got ${rows} on ${objects}")
  endif()
  string(JSON single GET "${out}" single_tree_avg)
  string(JSON forest GET "${out}" forest_avg)
  string(JSON ten GET "${out}" rows 11 accuracy)
  string(JSON paper_ten GET "${out}" rows 11 paper_accuracy)
  if(NOT paper_ten STREQUAL "0.7722")
    message(FATAL_ERROR "row 12 must carry the paper's 77.22 %, got ${paper_ten}")
  endif()
  # Chance is 1/80; the forests must beat the single trees, as the paper reports.
  if(single LESS 0.2 OR NOT forest GREATER single OR ten LESS 0.5)
    message(FATAL_ERROR "implausible accuracies: single ${single}, forest ${forest}, 10 trees ${ten}")
  endif()
  message(STATUS "${protocol}: single trees ${single}, forests ${forest}, 10 trees ${ten}")
  if(protocol STREQUAL "paper")
    set(object "${out}")
  endif()
endforeach()
# The paper method's feature: the object's mean colour by default, closer to Table 1 than the
# whole image's (bench/RESULTS.md: 14.9 against 19.9 points on average).
string(JSON feature GET "${out}" feature)
if(NOT feature STREQUAL "object_mean")
  message(FATAL_ERROR "the paper method's default feature must be object_mean, got ${feature}")
endif()
lfr_run(whole eval coil --dir "${DIR}" --method paper --config table1 --protocol paper
        --feature image-mean --json)
string(JSON whole_difference GET "${whole}" paper_mean_abs_difference)
string(JSON object_difference GET "${object}" paper_mean_abs_difference)
message(STATUS "against Table 1: image_mean ${whole_difference}, object_mean ${object_difference}")
if(NOT object_difference LESS whole_difference)
  message(FATAL_ERROR "object_mean (${object_difference}) must be closer to Table 1 than "
                      "image_mean (${whole_difference})")
endif()
# Leaves holding class sets (the default, 10) against the complete tree: closer to Table 1.
lfr_run(complete eval coil --dir "${DIR}" --method paper --config table1 --protocol paper
        --leaf-classes 1 --json)
string(JSON complete_difference GET "${complete}" paper_mean_abs_difference)
string(JSON leaf_classes GET "${object}" leaf_classes)
message(STATUS "against Table 1: complete trees ${complete_difference}, leaves of "
               "${leaf_classes} classes ${object_difference}")
if(NOT leaf_classes EQUAL 10 OR NOT object_difference LESS complete_difference)
  message(FATAL_ERROR "leaves of ${leaf_classes} classes (${object_difference}) must be closer "
                      "to Table 1 than complete trees (${complete_difference})")
endif()
# heldout: the row trained on every view has nothing left to test.
string(JSON first TYPE "${out}" rows 0 accuracy)
if(NOT first STREQUAL "NULL")
  message(FATAL_ERROR "heldout row 1 (all views trained) must have no accuracy, got ${first}")
endif()

# The improved pre-stage on sparse training views, held-out test views: the short candidate
# list holds the right class (the recorded figures are in bench/RESULTS.md; the bounds here
# leave room below them).
foreach(config every35 every90)
  lfr_run(out eval coil --dir "${DIR}" --method improved
          --config ${config} --protocol heldout --json)
  lfr_expect_json_keys("lfr eval coil --method improved" "${out}" topk ms_per_image
                       yaw_error_deg_median)
  string(JSON top1 GET "${out}" topk 1)
  string(JSON top5 GET "${out}" topk 5)
  string(JSON top10 GET "${out}" topk 10)
  message(STATUS "improved ${config}: top-1 ${top1}, top-5 ${top5}, top-10 ${top10}")
  if(config STREQUAL "every35" AND (top1 LESS 0.98 OR top5 LESS 0.995))
    message(FATAL_ERROR "every35: top-1 ${top1}, top-5 ${top5}")
  endif()
  if(config STREQUAL "every90" AND top10 LESS 0.99)
    message(FATAL_ERROR "every90: top-10 ${top10}")
  endif()
endforeach()

