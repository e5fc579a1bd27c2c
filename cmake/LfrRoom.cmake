# One room library = one static library lfr_<name>, exported as lfr::<name>, public headers
# under <room>/include/lfr/<room>/. A room's code comes in up to three kinds, each its own
# library, so that what a vehicle links holds what runs in the vehicle and nothing else:
#   runtime  (default) the onboard module's code: lfr::platform, lfr::hal, lfr::lf, lfr::recog
#   sim      simulated devices, for the hardware-in-the-loop runner and the tests: lfr::hal_sim
#   offline  database and ground-truth building, for the lfr program: lfr::lf_offline,
#            lfr::recog_offline
# The kinds are kept in LFR_<KIND>_TARGETS (the install exports the runtime libraries by
# default and the others as components; a test checks no runtime archive holds their code).
function(lfr_add_room name)
  cmake_parse_arguments(ARG "" "KIND" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(NOT ARG_KIND)
    set(ARG_KIND runtime)
  endif()
  if(NOT ARG_KIND MATCHES "^(runtime|sim|offline)$")
    message(FATAL_ERROR "lfr_add_room(${name}): KIND ${ARG_KIND} is not runtime, sim or offline")
  endif()
  set(target lfr_${name})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(lfr::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME lfr_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # Private headers are named by concern from the room's src/ ("gige/gio_udp.hpp"), so a
  # header shared across concerns (gige <- sim) needs no "../" paths.
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  lfr_target_warnings(${target})
  string(TOUPPER ${ARG_KIND} kind)
  set_property(GLOBAL APPEND PROPERTY LFR_ROOM_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY LFR_${kind}_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY LFR_ROOM_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include/)
endfunction()
