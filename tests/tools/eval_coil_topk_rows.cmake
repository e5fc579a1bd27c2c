# lfr eval coil --method improved over several rows (Table 1's, on a small synthetic folder
# made by lfr_make_coil_folder).
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
# Several rows (Table 1, improved): the top-level topk is the mean of the rows' recalls, over
# the rows that had views to test (not the last row's): it lies within theirs, and it is not
# the last row's unless all are the same.
lfr_make_coil_folder("${DIR}" 12)
lfr_run(out eval coil --dir "${DIR}" --method improved --config table1 --protocol heldout --json)
string(JSON rows LENGTH "${out}" rows)
string(JSON counted GET "${out}" topk_rows)
string(JSON top1 GET "${out}" topk 1)
math(EXPR last "${rows} - 1")
set(n 0)
set(lowest 2)
set(highest -1)
foreach(i RANGE ${last})
  string(JSON type TYPE "${out}" rows ${i} topk 1)
  if(NOT type STREQUAL "NULL")
    string(JSON r GET "${out}" rows ${i} topk 1)
    math(EXPR n "${n} + 1")
    if(r LESS lowest)
      set(lowest ${r})
    endif()
    if(r GREATER highest)
      set(highest ${r})
    endif()
  endif()
endforeach()
string(JSON last_row GET "${out}" rows ${last} topk 1)
message(STATUS "improved table1: top-1 ${top1}, the mean of ${counted} rows (${lowest} to ${highest})")
if(NOT n EQUAL counted OR n LESS 2 OR top1 LESS lowest OR top1 GREATER highest
   OR (top1 EQUAL last_row AND lowest LESS highest))
  message(FATAL_ERROR "topk ${top1} over ${counted} rows; the rows' top-1 from ${lowest} to "
                      "${highest} in ${n} rows, the last ${last_row}")
endif()
