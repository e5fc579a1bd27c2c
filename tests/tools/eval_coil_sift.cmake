# lfr eval coil --stage sift|full on the first objects of the shared COIL-100 folder: the
# JSON the issue promises, the two stages at least as good as either alone, and the training
# database saved as a model file. The full 80-object figures are in bench/RESULTS.md.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${DIR}/obj1__0.png")
file(MAKE_DIRECTORY "${WORK}")
lfr_run(out eval coil --dir "${DIR}" --stage full
        --config every35 --protocol heldout --objects 12
        --database-out "${WORK}/every35.lfm" --json)
lfr_expect_json_keys("lfr eval coil --stage full" "${out}" config protocol objects prestage
                     sift_all two_stage)
string(JSON objects GET "${out}" objects)
string(JSON pre GET "${out}" prestage accuracy)
string(JSON all GET "${out}" sift_all accuracy)
string(JSON two GET "${out}" two_stage accuracy)
string(JSON wrong GET "${out}" sift_all verified_wrong)
string(JSON yaw GET "${out}" two_stage yaw_error_deg_median)
string(JSON trimmed GET "${out}" two_stage match_ms_per_image)
string(JSON untrimmed GET "${out}" sift_all match_ms_per_image)
message(STATUS "${objects} objects: prestage ${pre}, sift_all ${all}, two_stage ${two}, "
               "yaw ${yaw} deg, match ${trimmed} vs ${untrimmed} ms")
if(NOT objects EQUAL 12 OR two LESS 0.98 OR two LESS all OR all LESS 0.5 OR yaw GREATER 10)
  message(FATAL_ERROR "implausible: prestage ${pre}, sift_all ${all}, two_stage ${two}, yaw ${yaw}")
endif()
# Verified hypotheses are never of the wrong class on these views.
if(NOT wrong EQUAL 0)
  message(FATAL_ERROR "${wrong} verified hypotheses of the wrong class")
endif()
file(READ "${WORK}/every35.lfm" magic LIMIT 8 HEX)
if(NOT magic STREQUAL "4c46524d4f44454c")  # "LFRMODEL"
  message(FATAL_ERROR "--database-out wrote no model file")
endif()
# --stage sift: SIFT over every class beside the pre-stage, no two-stage figure; a budget.
lfr_run(out eval coil --dir "${DIR}" --stage sift
        --config every90 --protocol heldout --objects 4 --budget 30 --json)
lfr_expect_json_keys("lfr eval coil --stage sift" "${out}" prestage sift_all)
string(JSON budget GET "${out}" budget)
if(NOT budget EQUAL 30)
  message(FATAL_ERROR "--budget 30 reported as ${budget}")
endif()
string(JSON has_two ERROR_VARIABLE missing GET "${out}" two_stage)
if(NOT missing)
  message(FATAL_ERROR "--stage sift reported a two-stage figure")
endif()
