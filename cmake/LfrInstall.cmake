# cmake --install gives: the static archives, public headers, a CMake package
# (find_package(lfr CONFIG REQUIRED) -> lfr::platform, lfr::hal, lfr::lf, lfr::recog; the
# components `sim` -> lfr::hal_sim and `offline` -> lfr::lf_offline and lfr::recog_offline on
# request) and pkg-config files (lfr.pc for the runtime, lfr-sim.pc and lfr-offline.pc beside it).
include(CMakePackageConfigHelpers)

get_property(_lfr_room_includes GLOBAL PROPERTY LFR_ROOM_INCLUDE_DIRS)
list(REMOVE_DUPLICATES _lfr_room_includes)
install(DIRECTORY ${_lfr_room_includes} "${PROJECT_BINARY_DIR}/generated/include/"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(LFR_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lfr)
# One export set per kind (KIND:export set).
foreach(_lfr_pair RUNTIME:lfrTargets SIM:lfrSimTargets OFFLINE:lfrOfflineTargets)
  string(REPLACE ":" ";" _lfr_pair "${_lfr_pair}")
  list(GET _lfr_pair 0 _lfr_kind)
  list(GET _lfr_pair 1 _lfr_export)
  get_property(_lfr_targets GLOBAL PROPERTY LFR_${_lfr_kind}_TARGETS)
  if(NOT _lfr_targets)
    continue()
  endif()
  install(TARGETS ${_lfr_targets}
    EXPORT ${_lfr_export}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT ${_lfr_export} NAMESPACE lfr:: DESTINATION ${LFR_CMAKE_INSTALL_DIR})
endforeach()
# lf_offline's block encoders use libsquish where the build found it: the package finds it
# again for the `offline` component.
if(TARGET lfr_squish)
  set(LFR_OFFLINE_SQUISH ON)
else()
  set(LFR_OFFLINE_SQUISH OFF)
endif()
configure_package_config_file(cmake/lfrConfig.cmake.in
  "${PROJECT_BINARY_DIR}/lfrConfig.cmake"
  INSTALL_DESTINATION ${LFR_CMAKE_INSTALL_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/lfrConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/lfrConfig.cmake" "${PROJECT_BINARY_DIR}/lfrConfigVersion.cmake"
  DESTINATION ${LFR_CMAKE_INSTALL_DIR})

# One pkg-config file per kind: lfr.pc (runtime), lfr-sim.pc and lfr-offline.pc, which
# require lfr.pc. Libraries in link order: the room that uses comes before the room it uses.
# Relocatable: the prefix is found from the .pc file's own place, so `--prefix` at install
# time works without reconfiguring.
file(RELATIVE_PATH LFR_PC_PREFIX_REL "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
function(lfr_write_pc name description requires libs)
  # configure_file reads these names from the function's scope (@ONLY).
  set(LFR_PC_NAME ${name})
  set(LFR_PC_DESCRIPTION "${description}")
  set(LFR_PC_REQUIRES "${requires}")
  set(LFR_PC_LIBS "${libs}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/lfr.pc.in "${PROJECT_BINARY_DIR}/${name}.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/${name}.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()
set(_lfr_offline_libs "-llfr_recog_offline -llfr_lf_offline")
if(LFR_OFFLINE_SQUISH)
  string(APPEND _lfr_offline_libs " -lsquish")
endif()
lfr_write_pc(lfr "${PROJECT_DESCRIPTION}" "" "-llfr_recog -llfr_lf -llfr_hal -llfr_platform")
lfr_write_pc(lfr-sim "lfr's simulated devices (for hardware-in-the-loop runs and tests)"
  "lfr = ${PROJECT_VERSION}" "-llfr_hal_sim")
lfr_write_pc(lfr-offline "lfr's offline code: meshes, ground truth, acquisition, codec encoders"
  "lfr = ${PROJECT_VERSION}" "${_lfr_offline_libs}")
