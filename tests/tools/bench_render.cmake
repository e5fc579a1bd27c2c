# lfr bench render --json on a small light field: the figures it promises are there.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
lfr_require_data("${MODEL}")
execute_process(COMMAND ${emulator} "${LFR}" acquire --model "${MODEL}" --cameras 42 --res 64
                        --out "${OUT}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lfr acquire failed (${rc})")
endif()
execute_process(COMMAND ${emulator} "${LFR}" bench render --lf "${OUT}" --size 32x32 --mode fast
                        --threads 2 --views 200 --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lfr bench render failed (${rc}):\n${out}\n${err}")
endif()
lfr_expect_json_keys("lfr bench render" "${out}" mode fps ms_median ms_p99)
message(STATUS "${out}")
