# lfr acquire on one real model, then lfr inspect, lfr render and lfr lf-quality on the
# result: the file must load, its cameras must see the object, and its views must look like
# the mesh.
#   -DLFR=<lfr> -DMODEL=<path> -DOUT=<file.lf> [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODEL}")
lfr_run(out acquire --model "${MODEL}" --cameras 42 --res 64 --out "${OUT}" --json)
lfr_expect_json_keys("lfr acquire" "${out}" cameras resolution codec bytes seconds)
string(JSON cameras GET "${out}" cameras)
if(NOT cameras EQUAL 42)
  message(FATAL_ERROR "expected 42 cameras:\n${out}")
endif()
lfr_run(info inspect --lf "${OUT}" --json --maps "${OUT}.png")
string(JSON coverage GET "${info}" texel_coverage)
if(coverage LESS 0.05)
  message(FATAL_ERROR "the cameras hardly see the object (coverage ${coverage}):\n${info}")
endif()
if(NOT EXISTS "${OUT}.png")
  message(FATAL_ERROR "lfr inspect --maps wrote no picture")
endif()
lfr_run(view render --lf "${OUT}" --size 64x48 --mode fast --out "${OUT}.view.png"
        --depth-out "${OUT}.depth.png" --json)
if(NOT EXISTS "${OUT}.view.png" OR NOT EXISTS "${OUT}.depth.png")
  message(FATAL_ERROR "lfr render wrote no pictures:\n${view}")
endif()
string(JSON covered GET "${view}" covered_pixels)
if(covered LESS 100)
  message(FATAL_ERROR "lfr render shows almost nothing:\n${view}")
endif()
lfr_run(quality lf-quality --model "${MODEL}" --lf "${OUT}" --views 2 --size 48x48 --mode fast
        --json)
lfr_expect_json_keys("lfr lf-quality" "${quality}" mode views psnr_db_mean psnr_db_min coverage_iou)
# Even this small light field (42 cameras, 64x64) must clearly resemble the mesh.
string(JSON iou GET "${quality}" coverage_iou)
if(iou LESS 0.8)
  message(FATAL_ERROR "light-field views do not match the mesh:\n${quality}")
endif()
message(STATUS "${out}\n${view}\n${quality}")
