# mold instead of the system linker where it is installed: CI links some twenty executables
# in each of six presets, and after a session every object comes from the compiler cache,
# so linking is much of what is left of a build. LFR_FAST_LINKER=OFF keeps the default.
#
# -fuse-ld=mold serves the native GCC and Clang; a cross GCC looks for
# <target>-ld.mold and finds none, so it is pointed at mold's own `ld` (Debian puts it in
# /usr/libexec/mold for exactly this) with -B. mold reads the target from the objects.
option(LFR_FAST_LINKER "Link with mold when it is installed" ON)
if(LFR_FAST_LINKER)
  find_program(LFR_MOLD mold)
  find_path(LFR_MOLD_LD_DIR ld PATHS /usr/libexec/mold NO_DEFAULT_PATH)
  include(CheckCXXSourceCompiles)
  set(lfr_link_choice "")
  if(LFR_MOLD)
    set(lfr_candidates "-fuse-ld=mold")
    if(LFR_MOLD_LD_DIR)
      list(APPEND lfr_candidates "-B${LFR_MOLD_LD_DIR}")
    endif()
    set(lfr_i 0)
    foreach(lfr_flag IN LISTS lfr_candidates)
      set(CMAKE_REQUIRED_LINK_OPTIONS ${lfr_flag})
      check_cxx_source_compiles("int main() { return 0; }" LFR_LINKS_WITH_MOLD_${lfr_i})
      unset(CMAKE_REQUIRED_LINK_OPTIONS)
      if(LFR_LINKS_WITH_MOLD_${lfr_i})
        set(lfr_link_choice ${lfr_flag})
        break()
      endif()
      math(EXPR lfr_i "${lfr_i} + 1")
    endforeach()
  endif()
  if(lfr_link_choice)
    add_link_options(${lfr_link_choice})
    message(STATUS "lfr: linker: mold (${lfr_link_choice})")
  else()
    message(STATUS "lfr: linker: the compiler's default (install mold for faster links)")
  endif()
endif()
