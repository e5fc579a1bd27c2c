# The archives are static libraries of objects for the target (x86-64 here, AArch64 in the
# aarch64 preset).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(expect "ARM aarch64")
else()
  set(expect "x86-64")
endif()
get_property(rooms GLOBAL PROPERTY LFR_ROOM_TARGETS)
set(archives "")
foreach(room IN LISTS rooms)
  list(APPEND archives "$<TARGET_FILE:${room}>")
endforeach()
# '|' rather than ';' so that the list survives as one command-line argument.
list(JOIN archives "|" archives)
add_test(NAME archives_hold_target_objects
  COMMAND ${CMAKE_COMMAND} "-DAR=${CMAKE_AR}" "-DARCHIVES=${archives}" "-DEXPECT=${expect}"
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/unpacked
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_archives.cmake)
set_tests_properties(archives_hold_target_objects PROPERTIES LABELS build)
