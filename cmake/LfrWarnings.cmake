# Warning flags for lfr's own targets. Third-party code (GoogleTest, ...) keeps its own flags.
option(LFR_WERROR "Treat warnings in lfr's own code as errors" ON)

set(_lfr_common_warnings
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual
  -Wcast-align -Wformat=2 -Wimplicit-fallthrough -Wmissing-declarations)
# Conversion warnings catch the silent narrowing that bites image and buffer arithmetic;
# tests opt out because literals in assertions would drown real findings.
set(_lfr_strict_warnings -Wconversion -Wsign-conversion -Wold-style-cast)

function(lfr_target_warnings target)
  cmake_parse_arguments(ARG "RELAXED" "" "" ${ARGN})
  set(flags ${_lfr_common_warnings})
  if(NOT ARG_RELAXED)
    list(APPEND flags ${_lfr_strict_warnings})
  endif()
  if(LFR_WERROR)
    list(APPEND flags -Werror)
  endif()
  target_compile_options(${target} PRIVATE "$<$<COMPILE_LANGUAGE:CXX>:${flags}>")
endfunction()
