# Runs a program and checks its exit status and output (used by ctest through cmake -P).
#   -DPROGRAM=<path> -DARGS="a b" -DEXPECT_RC=<n>|nonzero -DEXPECT_REGEX=<regex on stdout+stderr>
#   [-DEMULATOR="qemu-aarch64 -L ..."]
#   [-DJSON_KEYS="k1;k2"]: stdout must be one JSON object having these keys.
separate_arguments(args UNIX_COMMAND "${ARGS}")
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
execute_process(COMMAND ${emulator} "${PROGRAM}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(EXPECT_RC STREQUAL "nonzero")
  if(rc STREQUAL "0")
    message(FATAL_ERROR "${PROGRAM} ${ARGS}: exit status 0, expected a failure\n${out}\n${err}")
  endif()
elseif(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: exit status ${rc}, expected ${EXPECT_RC}\n${out}\n${err}")
endif()
if(DEFINED EXPECT_REGEX AND NOT "${out}${err}" MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "${PROGRAM} ${ARGS}: output does not match '${EXPECT_REGEX}':\n${out}\n${err}")
endif()
include(${CMAKE_CURRENT_LIST_DIR}/script_checks.cmake)
lfr_expect_json_keys("${PROGRAM} ${ARGS}" "${out}" ${JSON_KEYS})
