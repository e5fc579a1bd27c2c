# lfr acquire on a PLY mesh with vertex colours (written here: an octahedron whose six
# vertices are red, green, blue, cyan, magenta, yellow), then lfr inspect on the result.
#   -DLFR=<lfr> -DWORK=<dir> [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
file(MAKE_DIRECTORY "${WORK}")
file(WRITE "${WORK}/octahedron.ply" "ply
format ascii 1.0
element vertex 6
property float x
property float y
property float z
property uchar red
property uchar green
property uchar blue
element face 8
property list uchar int vertex_indices
end_header
0.1 0 0 255 0 0
-0.1 0 0 0 255 255
0 0.1 0 0 255 0
0 -0.1 0 255 0 255
0 0 0.1 0 0 255
0 0 -0.1 255 255 0
3 0 2 4
3 2 1 4
3 1 3 4
3 3 0 4
3 2 0 5
3 1 2 5
3 3 1 5
3 0 3 5
")
execute_process(COMMAND ${emulator} "${LFR}" acquire --model "${WORK}/octahedron.ply" --cameras 42
                        --res 64 --out "${WORK}/octahedron.lf" --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lfr acquire on PLY failed (${rc}):\n${out}\n${err}")
endif()
string(JSON radius GET "${out}" object_radius_m)
if(radius LESS 0.099 OR radius GREATER 0.102)
  message(FATAL_ERROR "the octahedron's bounding radius should be 0.1 m:\n${out}")
endif()
execute_process(COMMAND ${emulator} "${LFR}" render --lf "${WORK}/octahedron.lf" --size 32x32
                        --out "${WORK}/octahedron.png" --json
  RESULT_VARIABLE rc OUTPUT_VARIABLE view ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lfr render failed (${rc}):\n${view}\n${err}")
endif()
lfr_expect_json_keys("lfr render" "${view}" covered_pixels)
message(STATUS "${out}\n${view}")
