# lfr acquire on a PLY mesh with vertex colours (written here: an octahedron whose six
# vertices are red, green, blue, cyan, magenta, yellow), then lfr inspect on the result.
#   -DLFR=<lfr> -DWORK=<dir> [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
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
lfr_run(out acquire --model "${WORK}/octahedron.ply" --cameras 42
        --res 64 --out "${WORK}/octahedron.lf" --json)
string(JSON radius GET "${out}" object_radius_m)
if(radius LESS 0.099 OR radius GREATER 0.102)
  message(FATAL_ERROR "the octahedron's bounding radius should be 0.1 m:\n${out}")
endif()
lfr_run(view render --lf "${WORK}/octahedron.lf" --size 32x32
        --out "${WORK}/octahedron.png" --json)
lfr_expect_json_keys("lfr render" "${view}" covered_pixels)
message(STATUS "${out}\n${view}")
