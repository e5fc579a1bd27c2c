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

# What a vehicle links holds no simulator or offline code (see cmake/LfrRoom.cmake's kinds).
get_property(runtime_rooms GLOBAL PROPERTY LFR_RUNTIME_TARGETS)
get_property(sim_rooms GLOBAL PROPERTY LFR_SIM_TARGETS)
get_property(offline_rooms GLOBAL PROPERTY LFR_OFFLINE_TARGETS)
set(runtime_archives "")
foreach(room IN LISTS runtime_rooms)
  list(APPEND runtime_archives "$<TARGET_FILE:${room}>")
endforeach()
set(other_archives "")
foreach(room IN LISTS sim_rooms offline_rooms)
  list(APPEND other_archives "$<TARGET_FILE:${room}>")
endforeach()
list(JOIN runtime_archives "|" runtime_archives)
list(JOIN other_archives "|" other_archives)
add_test(NAME runtime_archives_hold_no_sim_or_offline_code
  COMMAND ${CMAKE_COMMAND} "-DNM=${CMAKE_NM}" "-DRUNTIME=${runtime_archives}"
          "-DOTHERS=${other_archives}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_runtime_archives.cmake)
set_tests_properties(runtime_archives_hold_no_sim_or_offline_code PROPERTIES LABELS build)
