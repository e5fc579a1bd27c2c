# The duck from behind, with depth: its silhouette and its points fit the duck seen from the
# front as well, and on these frames every (view, roll) pair the templates rank first is
# the front. The recogniser's initial poses include the best pair's twins about the object's
# own axes, and the colours tell them apart: every frame right (ADD-0.1d 1.0; before the
# twins were among the initial poses it was 0.0, as it still is with flip_twins = false,
# which this test checks too: were that to pass, the frames would no longer test the twins).
# Generous deadlines: what is checked is the answer, not the time.
#   -DLFR=<lfr> -DMODELS=<models folder> -DWORK=<dir> [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODELS}/duck/duck.obj")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
function(write_scenario path twins)
  file(WRITE "${path}" "name = \"duck-from-behind\"
duration_s = 0.2
seed = 1
mode = \"simulated\"
[objects]
models = [\"duck\"]
cameras = 162
resolution = 128
views = 162
[camera]
width = 640
height = 480
fx = 525.0
fy = 525.0
cx = 319.5
cy = 239.5
depth = true
noise = true
[pipeline]
frame_rate_hz = 30.0
latency_budget_ms = 60000.0
work_budget_ms = 50000.0
workers = 1
[recogniser]
levels = [32]
refine_iterations = 4
start_iterations = 1
flip_twins = ${twins}
[[trajectory]]
object = \"duck\"
from_s = 0.0
to_s = 0.2
start = [0.4, 0.13, 5.08, 20.0, 42.0, 8.5]
end = [0.5, 0.16, 5.04, 20.0, 46.0, 9.2]
[thresholds]
add_01d = 1.0
")
endfunction()
write_scenario("${WORK}/twins.toml" true)
write_scenario("${WORK}/no-twins.toml" false)
lfr_run(run hil --scenario "${WORK}/twins.toml" --models "${MODELS}" --cache "${WORK}/cache"
        --json)
lfr_expect_json_true("lfr hil" "${run}" conserved pass)
string(JSON processed GET "${run}" processed)
if(NOT processed EQUAL 6)
  message(FATAL_ERROR "lfr hil: 6 frames processed expected:\n${run}")
endif()
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
execute_process(COMMAND ${emulator} "${LFR}" hil --scenario "${WORK}/no-twins.toml"
                        --models "${MODELS}" --cache "${WORK}/cache" --json
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "add_01d")
  message(FATAL_ERROR "without the twins the duck from behind should be taken for its front "
                      "(add_01d under 1.0); if it no longer is, these frames test nothing: ${rc}\n"
                      "${out}\n${err}")
endif()
