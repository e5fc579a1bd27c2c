# lfr bench render --json on a small light field: the figures it promises are there.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODEL}")
lfr_run(acquired acquire --model "${MODEL}" --cameras 42 --res 64 --out "${OUT}")
lfr_run(out bench render --lf "${OUT}" --size 32x32 --mode fast --threads 2 --views 200 --json)
lfr_expect_json_keys("lfr bench render" "${out}" mode fps ms_median ms_p99)
message(STATUS "${out}")
