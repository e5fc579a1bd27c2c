# One room = one static library lfr_<room>, exported as lfr::<room>, public headers under
# <room>/include/lfr/<room>/.
function(lfr_add_room room)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target lfr_${room})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(lfr::${room} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${room} OUTPUT_NAME lfr_${room})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  lfr_target_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY LFR_ROOM_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY LFR_ROOM_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include/)
endfunction()
