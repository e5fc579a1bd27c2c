# clang-tidy's results, remembered: a translation unit that clang-tidy found clean is not run
# again while what it sees is unchanged. What it sees is its preprocessed source (the file
# and every header it includes, after the build's flags), the flags themselves, .clang-tidy
# and clang-tidy's version; the key is their SHA-256, with the source tree's path taken out so
# that another clone of the same sources finds the same keys. Run by ./lfr.sh lint:
#
#   cmake -DMODE=check -DBUILD=<build dir> -DROOT=<source root> -DCACHE=<dir> \
#         -DLIST=<file of sources> -DTIDY=<clang-tidy> -DOUT=<file> -P LfrTidyCache.cmake
#       writes to OUT the sources that need clang-tidy (one per line), noting their keys
#   cmake -DMODE=store -DCACHE=<dir> -DLIST=<file of sources> -P LfrTidyCache.cmake
#       remembers those sources (now found clean) as clean
cmake_minimum_required(VERSION 3.25)

foreach(v MODE CACHE LIST)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "LfrTidyCache: ${v} not given")
  endif()
endforeach()
file(STRINGS "${LIST}" sources)
file(MAKE_DIRECTORY "${CACHE}/clean" "${CACHE}/pending")

function(pending_name source out)
  string(SHA256 h "${source}")
  set(${out} "${CACHE}/pending/${h}" PARENT_SCOPE)
endfunction()

if(MODE STREQUAL "store")
  foreach(source IN LISTS sources)
    pending_name("${source}" pending)
    if(EXISTS "${pending}")
      file(READ "${pending}" key)
      file(TOUCH "${CACHE}/clean/${key}")
      file(REMOVE "${pending}")
    endif()
  endforeach()
  return()
endif()

foreach(v BUILD ROOT TIDY OUT)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "LfrTidyCache: ${v} not given")
  endif()
endforeach()
file(WRITE "${OUT}" "")
execute_process(COMMAND "${TIDY}" --version OUTPUT_VARIABLE tidy_version)
file(READ "${ROOT}/.clang-tidy" tidy_config)
string(SHA256 fixed "${tidy_version}${tidy_config}")

# The compile command of each source.
file(READ "${BUILD}/compile_commands.json" db)
string(JSON count LENGTH "${db}")
math(EXPR last "${count} - 1")
foreach(i RANGE ${last})
  string(JSON file GET "${db}" ${i} file)
  string(JSON command GET "${db}" ${i} command)
  string(JSON directory GET "${db}" ${i} directory)
  string(SHA256 id "${file}")
  set(command_${id} "${command}")
  set(directory_${id} "${directory}")
endforeach()

foreach(source IN LISTS sources)
  set(path "${ROOT}/${source}")
  string(SHA256 id "${path}")
  if(NOT DEFINED command_${id})
    # Not compiled in this build (an unavailable-backend stand-in): clang-tidy infers its
    # flags from a neighbour, so nothing to key on; always run.
    file(APPEND "${OUT}" "${source}\n")
    continue()
  endif()
  # The same command, preprocessing only, without line markers (they hold absolute paths).
  separate_arguments(args UNIX_COMMAND "${command_${id}}")
  set(pp_args "")
  set(skip FALSE)
  foreach(a IN LISTS args)
    if(skip)
      set(skip FALSE)
    elseif(a STREQUAL "-o")
      set(skip TRUE)
    elseif(a STREQUAL "-c")
      list(APPEND pp_args -E -P)
    elseif(a MATCHES "^-M")
      # dependency-file flags: not wanted here (and -MF takes a value)
      if(a STREQUAL "-MF" OR a STREQUAL "-MT" OR a STREQUAL "-MQ")
        set(skip TRUE)
      endif()
    else()
      list(APPEND pp_args "${a}")
    endif()
  endforeach()
  execute_process(COMMAND ${pp_args} WORKING_DIRECTORY "${directory_${id}}"
                  OUTPUT_VARIABLE preprocessed RESULT_VARIABLE rc ERROR_QUIET)
  if(NOT rc EQUAL 0)
    file(APPEND "${OUT}" "${source}\n")  # cannot tell: let clang-tidy say
    continue()
  endif()
  string(REPLACE "${ROOT}" "" preprocessed "${preprocessed}")
  string(REPLACE "${ROOT}" "" flags "${command_${id}}")
  string(SHA256 key "${fixed}${source}${flags}${preprocessed}")
  if(EXISTS "${CACHE}/clean/${key}")
    continue()
  endif()
  pending_name("${source}" pending)
  file(WRITE "${pending}" "${key}")
  file(APPEND "${OUT}" "${source}\n")
endforeach()
