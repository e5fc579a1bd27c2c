# lfr pose and lfr eval pose on real models: light fields and a database made through the
# eval's cache, frames rendered from the meshes; the JSON each command promises, the pose
# drawn as a picture, a database/light-field mismatch refused.
#   -DLFR=<lfr> -DDUCK=<obj> -DSPOT=<obj> -DWORK=<dir> [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${DUCK}")
lfr_require_data("${SPOT}")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
# A deadline no busy machine misses: what is checked here is the answers, not the time.
lfr_run(eval eval pose --models "${DUCK}" "${SPOT}" --n 4 --depth --cameras 162 --res 128
        --views 42 --deadline-ms 100000 --cache "${WORK}/cache" --pictures "${WORK}/pictures"
        --per-frame --json)
lfr_expect_json_keys("lfr eval pose" "${eval}" n class_accuracy add_01d rot_err_deg_median
                     rot_err_deg_p95 trans_err_mm_median ms_p50 ms_p99 variants frames statuses)
string(JSON variants GET "${eval}" variants)
lfr_expect_json_keys("lfr eval pose" "${variants}" pnp_only pnp_refine views_refine)
string(JSON converged ERROR_VARIABLE none GET "${eval}" statuses converged)
if(NOT converged EQUAL 4)
  message(FATAL_ERROR "lfr eval pose: every frame should converge long before its deadline:\n${eval}")
endif()
string(JSON n GET "${eval}" n)
string(JSON accuracy GET "${eval}" class_accuracy)
if(NOT n EQUAL 4 OR accuracy LESS 0.5)
  message(FATAL_ERROR "lfr eval pose: 4 frames, most of the right class expected:\n${eval}")
endif()
foreach(picture best worst)
  if(NOT EXISTS "${WORK}/pictures/${picture}.png")
    message(FATAL_ERROR "lfr eval pose --pictures wrote no ${picture}.png")
  endif()
endforeach()
# lfr pose on a frame of the duck's light field, with the database the eval trained.
file(GLOB lfs "${WORK}/cache/*.lf")
file(GLOB dbs "${WORK}/cache/objects-*.lfm")
list(LENGTH lfs lf_count)
list(LENGTH dbs db_count)
if(NOT lf_count EQUAL 2 OR NOT db_count EQUAL 1)
  message(FATAL_ERROR "the cache should hold two light fields and one database: ${lfs} ${dbs}")
endif()
list(GET lfs 0 duck_lf)
list(GET lfs 1 spot_lf)
lfr_run(frame render --lf "${duck_lf}" --size 320x240 --K 300,300,160,120
        --pose 0.4,0.9,0.1,0.1,-0.1,7 --out "${WORK}/frame.png" --depth-out "${WORK}/depth.png")
lfr_run(pose pose --db "${dbs}" --lf "${duck_lf}" --lf "${spot_lf}" --image "${WORK}/frame.png"
        --depth "${WORK}/depth.png" --K 300,300,160,120 --deadline-ms 100000
        --render-out "${WORK}/pose.png" --json)
lfr_expect_json_keys("lfr pose" "${pose}" class R t score iterations ms status stages candidates)
string(JSON stages GET "${pose}" stages)
lfr_expect_json_keys("lfr pose" "${stages}" find prestage sift initialise refine)
string(JSON class GET "${pose}" class)
string(JSON r_len LENGTH "${pose}" R)
string(JSON t_len LENGTH "${pose}" t)
if(NOT class MATCHES "duck" OR NOT r_len EQUAL 9 OR NOT t_len EQUAL 3)
  message(FATAL_ERROR "lfr pose: the duck, a 3x3 R and a 3-vector t expected:\n${pose}")
endif()
if(NOT EXISTS "${WORK}/pose.png")
  message(FATAL_ERROR "lfr pose --render-out wrote no picture")
endif()
# A database with only one of its light fields: refused, naming the missing object.
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
execute_process(COMMAND ${emulator} "${LFR}" pose --db "${dbs}" --lf "${duck_lf}"
                        --image "${WORK}/frame.png" --K 300,300,160,120
  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 1 OR NOT err MATCHES "no --lf given is it")
  message(FATAL_ERROR "lfr pose without a database object's light field: exit 1 and a clear error expected, got ${rc}: ${err}")
endif()
message(STATUS "${eval}\n${pose}")
