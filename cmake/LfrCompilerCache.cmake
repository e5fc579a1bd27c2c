# A compiler cache (ccache) in front of the compilers where it is installed: CI builds six
# presets, and after a session most of their objects are unchanged. ./lfr.sh sets
# CCACHE_BASEDIR to the repository root (and the cache to ignore the build folder), so a
# fresh clone in another folder hits the objects another checkout compiled. LFR_CCACHE=OFF,
# or a launcher set by the user, turns it off.
option(LFR_CCACHE "Compile through ccache when it is installed" ON)
if(LFR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER AND NOT CMAKE_C_COMPILER_LAUNCHER)
  find_program(LFR_CCACHE_PROGRAM ccache)
  if(LFR_CCACHE_PROGRAM)
    set(CMAKE_C_COMPILER_LAUNCHER "${LFR_CCACHE_PROGRAM}")
    set(CMAKE_CXX_COMPILER_LAUNCHER "${LFR_CCACHE_PROGRAM}")
    message(STATUS "lfr: compiler cache: ${LFR_CCACHE_PROGRAM}")
  else()
    message(STATUS "lfr: compiler cache: none (install ccache, or ./lfr.sh deps)")
  endif()
endif()
