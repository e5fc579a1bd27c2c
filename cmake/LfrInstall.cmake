# cmake --install gives: the static archives, public headers, a CMake package
# (find_package(lfr CONFIG REQUIRED) -> lfr::platform, lfr::hal, lfr::lf, lfr::recog)
# and a pkg-config file (lfr.pc).
include(CMakePackageConfigHelpers)

get_property(_lfr_rooms GLOBAL PROPERTY LFR_ROOM_TARGETS)
get_property(_lfr_room_includes GLOBAL PROPERTY LFR_ROOM_INCLUDE_DIRS)

install(TARGETS ${_lfr_rooms}
  EXPORT lfrTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${_lfr_room_includes} "${PROJECT_BINARY_DIR}/generated/include/"
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(LFR_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lfr)
install(EXPORT lfrTargets NAMESPACE lfr:: DESTINATION ${LFR_CMAKE_INSTALL_DIR})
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
set(LFR_PC_LIBS "-llfr_recog -llfr_lf -llfr_hal -llfr_platform")
configure_file(cmake/lfr.pc.in "${PROJECT_BINARY_DIR}/lfr.pc" @ONLY)
install(FILES "${PROJECT_BINARY_DIR}/lfr.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
