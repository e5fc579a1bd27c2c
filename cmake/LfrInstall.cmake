# cmake --install gives: the static archives, public headers, a CMake package
# (find_package(lfr CONFIG REQUIRED) -> lfr::platform, lfr::hal, lfr::lf, lfr::recog; the
# components `sim` -> lfr::hal_sim and `offline` -> lfr::lf_offline on request) and
# pkg-config files (lfr.pc for the runtime, lfr-sim.pc and lfr-offline.pc beside it).
include(CMakePackageConfigHelpers)

get_property(_lfr_room_includes GLOBAL PROPERTY LFR_ROOM_INCLUDE_DIRS)
list(REMOVE_DUPLICATES _lfr_room_includes)
install(DIRECTORY ${_lfr_room_includes} "${PROJECT_BINARY_DIR}/generated/include/"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(LFR_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lfr)
# One export set per kind: lfrTargets (runtime), lfrSimTargets, lfrOfflineTargets.
foreach(_lfr_kind RUNTIME SIM OFFLINE)
  get_property(_lfr_targets GLOBAL PROPERTY LFR_${_lfr_kind}_TARGETS)
  if(NOT _lfr_targets)
    continue()
  endif()
  if(_lfr_kind STREQUAL "RUNTIME")
    set(_lfr_export lfrTargets)
  elseif(_lfr_kind STREQUAL "SIM")
    set(_lfr_export lfrSimTargets)
  else()
    set(_lfr_export lfrOfflineTargets)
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

# Link order for pkg-config: the room that uses comes before the room it uses.
# Relocatable: the prefix is found from the .pc file's own place, so `--prefix` at install
# time works without reconfiguring.
file(RELATIVE_PATH LFR_PC_PREFIX_REL "/root/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/root")
set(LFR_PC_NAME lfr)
set(LFR_PC_DESCRIPTION "${PROJECT_DESCRIPTION}")
set(LFR_PC_REQUIRES "")
set(LFR_PC_LIBS "-llfr_recog -llfr_lf -llfr_hal -llfr_platform")
configure_file(cmake/lfr.pc.in "${PROJECT_BINARY_DIR}/lfr.pc" @ONLY)
set(LFR_PC_REQUIRES "lfr = ${PROJECT_VERSION}")
set(LFR_PC_NAME lfr-sim)
set(LFR_PC_DESCRIPTION "lfr's simulated devices (for hardware-in-the-loop runs and tests)")
set(LFR_PC_LIBS "-llfr_hal_sim")
configure_file(cmake/lfr.pc.in "${PROJECT_BINARY_DIR}/lfr-sim.pc" @ONLY)
set(LFR_PC_NAME lfr-offline)
set(LFR_PC_DESCRIPTION "lfr's offline code: meshes, ground truth, acquisition, codec encoders")
set(LFR_PC_LIBS "-llfr_lf_offline")
if(LFR_OFFLINE_SQUISH)
  string(APPEND LFR_PC_LIBS " -lsquish")
endif()
configure_file(cmake/lfr.pc.in "${PROJECT_BINARY_DIR}/lfr-offline.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/lfr.pc" "${PROJECT_BINARY_DIR}/lfr-sim.pc"
  "${PROJECT_BINARY_DIR}/lfr-offline.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
