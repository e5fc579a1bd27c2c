# Optional parts: each LFR_WITH_<NAME> defaults to ON when its dependency is found and OFF
# otherwise, and configure says which and why. An explicit ON with the dependency missing
# is an error rather than a silent downgrade.
find_package(PkgConfig QUIET)
find_package(Threads REQUIRED)

function(lfr_optional_part name description found)
  set(auto_var _LFR_AUTO_WITH_${name})
  if(DEFINED CACHE{LFR_WITH_${name}} AND (NOT DEFINED CACHE{${auto_var}}
     OR NOT "${LFR_WITH_${name}}" STREQUAL "${${auto_var}}"))
    # Given on the first configure (-D, a preset), or changed from what detection chose:
    # respect that.
    set(${auto_var} "user" CACHE INTERNAL "")
    set(how "set by user")
  else()
    # Still on automatic: follow detection, so installing a dependency later turns it on.
    if(found)
      set(value ON)
    else()
      set(value OFF)
    endif()
    set(LFR_WITH_${name} ${value} CACHE BOOL "Build with ${description}" FORCE)
    set(${auto_var} ${value} CACHE INTERNAL "")
    set(how "automatic")
  endif()
  if(found)
    set(state "found")
  else()
    set(state "not found")
  endif()
  if(LFR_WITH_${name} AND NOT found)
    message(FATAL_ERROR "lfr: LFR_WITH_${name}=ON but ${description} was not found. "
      "Install it (./lfr.sh deps) or configure with -DLFR_WITH_${name}=OFF.")
  endif()
  message(STATUS "lfr: LFR_WITH_${name} = ${LFR_WITH_${name}} (${description}: ${state}; ${how})")
endfunction()

macro(lfr_pkg prefix module)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(${prefix} QUIET IMPORTED_TARGET GLOBAL ${module})
  endif()
endmacro()

# EGL + GLES 3: headless rendering on vehicle boards and on Mesa llvmpipe.
lfr_pkg(LFR_EGL egl)
lfr_pkg(LFR_GLES glesv2)
find_path(LFR_GLES3_INCLUDE_DIR GLES3/gl3.h)
if(LFR_EGL_FOUND AND LFR_GLES_FOUND AND LFR_GLES3_INCLUDE_DIR)
  set(_found TRUE)
else()
  set(_found FALSE)
endif()
lfr_optional_part(GLES "EGL + OpenGL ES 3" ${_found})

lfr_pkg(LFR_ARAVIS aravis-0.8)
lfr_optional_part(ARAVIS "Aravis 0.8 (GigE Vision)" "${LFR_ARAVIS_FOUND}")

lfr_pkg(LFR_LIBUSB libusb-1.0)
lfr_optional_part(LIBUSB "libusb 1.0 (time-of-flight camera over USB)" "${LFR_LIBUSB_FOUND}")

lfr_pkg(LFR_GPIOD libgpiod)
lfr_optional_part(GPIOD "libgpiod (GPIO trigger)" "${LFR_GPIOD_FOUND}")

# umockdev: the emulated USB ToF device of the simulation library (lfr::hal_sim).
lfr_pkg(LFR_UMOCKDEV umockdev-1.0)
lfr_optional_part(UMOCKDEV "umockdev (the emulated USB time-of-flight device)"
                  "${LFR_UMOCKDEV_FOUND}")

# The offline tools: the lfr command-line program and its reference comparisons.
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs features2d calib3d)
find_package(assimp QUIET CONFIG)
find_package(CLI11 QUIET CONFIG)
find_package(nlohmann_json QUIET CONFIG)
# libsquish (BC1-BC5 encoding for the light-field codecs). Debian's libsquish.pc names a
# bogus include directory, so the library and header are found directly.
find_path(LFR_SQUISH_INCLUDE_DIR squish.h)
find_library(LFR_SQUISH_LIBRARY squish)
if(LFR_SQUISH_INCLUDE_DIR AND LFR_SQUISH_LIBRARY)
  set(libsquish_FOUND TRUE)
  if(NOT TARGET lfr_squish)
    add_library(lfr_squish UNKNOWN IMPORTED GLOBAL)
    set_target_properties(lfr_squish PROPERTIES IMPORTED_LOCATION "${LFR_SQUISH_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${LFR_SQUISH_INCLUDE_DIR}")
  endif()
else()
  set(libsquish_FOUND FALSE)
endif()
set(_missing "")
foreach(dep OpenCV assimp CLI11 nlohmann_json libsquish)
  if(NOT ${dep}_FOUND)
    list(APPEND _missing ${dep})
  endif()
endforeach()
if(_missing)
  list(JOIN _missing ", " _missing)
  set(_found FALSE)
  set(_tools_description "OpenCV, assimp, CLI11, nlohmann-json, libsquish (missing: ${_missing})")
else()
  set(_found TRUE)
  set(_tools_description "OpenCV, assimp, CLI11, nlohmann-json, libsquish")
endif()
lfr_optional_part(TOOLS "${_tools_description}" ${_found})
unset(_found)
unset(_missing)
