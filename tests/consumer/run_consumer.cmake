# Installs the lfr build at LFR_BUILD_DIR into a scratch prefix, then configures, builds and
# runs the consumer project against it (MODE cmake or pkgconfig). Invoked by ctest.
foreach(var LFR_BUILD_DIR WORK_DIR CONSUMER_SOURCE GENERATOR MODE)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: ${var} not given")
  endif()
endforeach()

function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix "${WORK_DIR}/prefix")
set(build "${WORK_DIR}/build")
file(REMOVE_RECURSE "${WORK_DIR}")
run_checked("install" ${CMAKE_COMMAND} --install "${LFR_BUILD_DIR}" --prefix "${prefix}")

set(args -S "${CONSUMER_SOURCE}" -B "${build}" -G "${GENERATOR}" "-DCMAKE_PREFIX_PATH=${prefix}")
if(TOOLCHAIN)
  list(APPEND args "-DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN}")
endif()
if(SANITIZE)
  # The archives were built with sanitizers; the consumer must link their runtimes too.
  list(APPEND args "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}"
                   "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE}")
endif()
if(MODE STREQUAL "pkgconfig")
  file(GLOB_RECURSE pc_files "${prefix}/*/lfr.pc")
  list(LENGTH pc_files n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "expected one installed lfr.pc, found: ${pc_files}")
  endif()
  get_filename_component(pc_dir "${pc_files}" DIRECTORY)
  list(APPEND args -DLFR_CONSUMER_USE_PKGCONFIG=ON "-DLFR_CONSUMER_PC_DIR=${pc_dir}")
endif()
run_checked("configure consumer (${MODE})" ${CMAKE_COMMAND} ${args})
run_checked("build consumer (${MODE})" ${CMAKE_COMMAND} --build "${build}")

separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
run_checked("run consumer" ${emulator} "${build}/lfr_consumer")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "lfr consumer ok")
  message(FATAL_ERROR "consumer printed: ${last_output}")
endif()
run_checked("run consumer (sim, offline)" ${emulator} "${build}/lfr_consumer_sim_offline")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "lfr consumer \\(sim, offline\\) ok")
  message(FATAL_ERROR "consumer (sim, offline) printed: ${last_output}")
endif()

# The onboard example (examples/onboard), built against the same installed package: it must
# build, link the runtime alone, and answer a configuration it cannot read with the reason.
if(EXAMPLE_SOURCE AND MODE STREQUAL "cmake")
  set(example_build "${WORK_DIR}/example")
  set(example_args -S "${EXAMPLE_SOURCE}" -B "${example_build}" -G "${GENERATOR}"
                   "-DCMAKE_PREFIX_PATH=${prefix}")
  if(TOOLCHAIN)
    list(APPEND example_args "-DCMAKE_TOOLCHAIN_FILE=${TOOLCHAIN}")
  endif()
  if(SANITIZE)
    list(APPEND example_args "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}"
                             "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE}")
  endif()
  run_checked("configure the onboard example" ${CMAKE_COMMAND} ${example_args})
  run_checked("build the onboard example" ${CMAKE_COMMAND} --build "${example_build}")
  execute_process(COMMAND ${emulator} "${example_build}/lfr_onboard_example"
                          "${WORK_DIR}/no-such.toml"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 1 OR NOT err MATCHES "no-such.toml: cannot be read")
    message(FATAL_ERROR "the onboard example answered a missing file with ${rc}:\n${out}\n${err}")
  endif()
  message(STATUS "onboard example: ${err}")
endif()
