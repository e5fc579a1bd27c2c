# Runs the lfr program and checks its exit status and output.
#   -DLFR=<path> -DARGS="a;b" -DEXPECT_RC=<n> -DEXPECT_REGEX=<regex on stdout+stderr>
#   [-DJSON_KEYS="k1;k2"]: stdout must be one JSON object having these keys.
separate_arguments(args UNIX_COMMAND "${ARGS}")
execute_process(COMMAND ${EMULATOR} "${LFR}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "lfr ${ARGS}: exit status ${rc}, expected ${EXPECT_RC}\n${out}\n${err}")
endif()
if(DEFINED EXPECT_REGEX AND NOT "${out}${err}" MATCHES "${EXPECT_REGEX}")
  message(FATAL_ERROR "lfr ${ARGS}: output does not match '${EXPECT_REGEX}':\n${out}\n${err}")
endif()
foreach(key IN LISTS JSON_KEYS)
  string(JSON value ERROR_VARIABLE json_error GET "${out}" ${key})
  if(json_error)
    message(FATAL_ERROR "lfr ${ARGS}: JSON lacks '${key}' (${json_error}):\n${out}")
  endif()
endforeach()
