# lfr bench render --json on a small light field: the figures it promises are there.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODEL}")
lfr_run(acquired acquire --model "${MODEL}" --cameras 42 --res 64 --out "${OUT}")
lfr_run(out bench render --lf "${OUT}" --size 32x32 --mode fast --threads 2 --views 200 --json)
lfr_expect_json_keys("lfr bench render" "${out}" mode fps ms_median ms_p99 resident_mb_before
                     resident_mb_after resident_mb_gl_context resident_mb_light_field)
message(STATUS "${out}")
# On GLES the context's own memory is told apart from the light field's.
lfr_run(gles bench render --lf "${OUT}" --size 32x32 --backend gles --decoded-maps --views 200 --json)
string(JSON backend GET "${gles}" backend)
string(JSON context_mb GET "${gles}" resident_mb_gl_context)
if(backend STREQUAL "gles" AND NOT context_mb GREATER 0)
  message(FATAL_ERROR "lfr bench render --backend gles reported no GL context memory: ${gles}")
endif()
message(STATUS "${gles}")
# Batched: K candidates per call, each compared with a view.
lfr_run(batched bench render --lf "${OUT}" --size 32x32 --mode fast --views 200 --batch 8 --json)
lfr_expect_json_keys("lfr bench render --batch" "${batched}" backend batch fps ms_median)
string(JSON batch GET "${batched}" batch)
if(NOT batch EQUAL 8)
  message(FATAL_ERROR "lfr bench render --batch 8 reported batch ${batch}")
endif()
message(STATUS "${batched}")
