# Shared pieces of the ctest scripts (run with cmake -P).
cmake_policy(VERSION 3.25)  # if() takes quoted strings as strings (CMP0054)

# Test data from ../shared/data: a missing file fails in CI (CI=true) and skips elsewhere
# (ctest marks the test skipped through SKIP_REGULAR_EXPRESSION "SKIPPED: test data missing").
# A macro, so that its return() ends the calling script.
macro(lfr_require_data path)
  if(NOT EXISTS "${path}")
    if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
      message(FATAL_ERROR "test data missing in CI: ${path}")
    endif()
    message("SKIPPED: test data missing: ${path}")
    return()
  endif()
endmacro()

# `json` must be one JSON object holding every key in the remaining arguments.
function(lfr_expect_json_keys what json)
  foreach(key IN LISTS ARGN)
    string(JSON value ERROR_VARIABLE json_error GET "${json}" ${key})
    if(json_error)
      message(FATAL_ERROR "${what}: JSON lacks '${key}' (${json_error}):\n${json}")
    endif()
  endforeach()
endfunction()

# Fails the script unless every named key of the JSON object is true.
function(lfr_expect_json_true what json)
  lfr_expect_json_keys("${what}" "${json}" ${ARGN})
  foreach(key IN LISTS ARGN)
    string(JSON value GET "${json}" ${key})
    if(NOT value)
      message(FATAL_ERROR "${what}: ${key} should hold:\n${json}")
    endif()
  endforeach()
endfunction()

# Runs lfr (under ${EMULATOR}, if set) with the remaining arguments and sets `out` to what
# it printed (and `out`_stderr to its diagnostics); a non-zero exit fails the script with the command and both of its outputs.
function(lfr_run out)
  separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
  execute_process(COMMAND ${emulator} "${LFR}" ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "lfr ${command} failed (${rc}):\n${stdout}\n${stderr}")
  endif()
  set(${out} "${stdout}" PARENT_SCOPE)
  set(${out}_stderr "${stderr}" PARENT_SCOPE)
endfunction()

# A synthetic COIL folder of `objects` objects at `dir` (emptied first), made by
# lfr_make_coil_folder (${MAKE_FOLDER}, under ${EMULATOR}).
function(lfr_make_coil_folder dir objects)
  separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
  file(REMOVE_RECURSE "${dir}")
  file(MAKE_DIRECTORY "${dir}")
  execute_process(COMMAND ${emulator} "${MAKE_FOLDER}" "${dir}" ${objects} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "lfr_make_coil_folder failed (${rc})")
  endif()
endfunction()
