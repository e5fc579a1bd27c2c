# lfr hil: every scenario in the repository reads and checks; a small scenario with every fault
# runs in simulated time through the real pipeline (light fields and database through the cache)
# and says, in the JSON the README promises, that every frame is accounted for, and writes its
# report; a broken
# scenario is refused with the file, the line and the key.
#   -DLFR=<lfr> -DMODELS=<models folder> -DSCENARIOS=<scenarios folder> -DWORK=<dir>
#   [-DFRAMES=<frames of the faulted run>] [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODELS}/duck/duck.obj")
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
foreach(name nominal lossy-network disconnect overload soak)
  lfr_run(checked hil --scenario "${SCENARIOS}/${name}.toml" --check)
  if(NOT checked MATCHES "${name}: .*valid")
    message(FATAL_ERROR "lfr hil --check ${name}: ${checked}")
  endif()
endforeach()

# Two objects, small light fields, faults throughout: frames lost, triggers missed, the camera
# gone for half a second, the capture clock jumping back and forth.
file(WRITE "${WORK}/faults.toml" [=[
name = "faults"
duration_s = 2.0
seed = 3
mode = "simulated"
repeat_s = 2.0
[objects]
models = ["duck", "spot"]
cameras = 162
resolution = 128
views = 42
[camera]
width = 320
height = 240
fx = 262.5
fy = 262.5
cx = 159.5
cy = 119.5
[pipeline]
frame_rate_hz = 30.0
latency_budget_ms = 100.0
work_budget_ms = 40.0
workers = 2
[[trajectory]]
object = "duck"
from_s = 0.0
to_s = 0.9
start = [-0.3, 0.0, 5.0, 20.0, 0.0, 0.0]
end = [0.3, 0.1, 5.0, 20.0, 40.0, 0.0]
[[trajectory]]
object = "spot"
from_s = 1.0
to_s = 2.0
start = [0.2, 0.0, 5.5, 0.0, 90.0, 0.0]
end = [-0.2, 0.0, 5.5, 0.0, 120.0, 0.0]
[faults]
frame_loss = 0.1
trigger_loss = 0.05
disconnects = [[0.5, 0.8]]
timestamp_jumps = [[1.2, -0.5], [1.4, 0.5]]
[thresholds]
resume_within_s = 2.0
conserved = true
]=])
if(NOT FRAMES)
  set(FRAMES 60)
endif()
lfr_run(run hil --scenario "${WORK}/faults.toml" --models "${MODELS}" --cache "${WORK}/cache"
        --simulated-time --frames ${FRAMES} --report "${WORK}/report" --json)
lfr_expect_json_keys("lfr hil" "${run}" frames_received processed dropped conserved
                     deadline_misses degraded class_accuracy add_01d ms_p50 ms_p99 ms_max
                     not_sent levels resume_s pass)
lfr_expect_json_true("lfr hil" "${run}" conserved pass)
string(JSON triggered GET "${run}" frames_triggered)
string(JSON not_sent GET "${run}" not_sent)
string(JSON lost ERROR_VARIABLE none GET "${run}" dropped incomplete_transfer)
string(JSON late ERROR_VARIABLE none GET "${run}" dropped deadline_missed)
if(NOT triggered EQUAL FRAMES OR not_sent LESS 9 OR NOT lost GREATER 0 OR NOT late GREATER 0)
  message(FATAL_ERROR "lfr hil: ${FRAMES} triggers, >= 9 not sent (the disconnect), frames lost "
                      "in transfer and frames dropped as late (the clock's jump) expected:\n${run}")
endif()

# The report: its pictures and its files.
foreach(file frames.png latency.png timeline.png summary.json frames.jsonl samples.jsonl README.md)
  if(NOT EXISTS "${WORK}/report/${file}")
    message(FATAL_ERROR "lfr hil --report wrote no ${file}")
  endif()
endforeach()
file(STRINGS "${WORK}/report/frames.jsonl" frame_lines)
list(LENGTH frame_lines frame_count)
if(NOT frame_count EQUAL FRAMES)
  message(FATAL_ERROR "frames.jsonl: ${frame_count} lines for ${FRAMES} frames")
endif()

# A scenario with a key out of range names it.
file(WRITE "${WORK}/broken.toml" "name = \"broken\"\n[objects]\nmodels = [\"duck\"]\n[camera]\nwidth = 64\nheight = 48\nfx = 50\nfy = 50\ncx = 32\ncy = 24\n[pipeline]\nworkers = 99\n")
separate_arguments(emulator UNIX_COMMAND "${EMULATOR}")
execute_process(COMMAND ${emulator} "${LFR}" hil --scenario "${WORK}/broken.toml" --check
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1 OR NOT err MATCHES "broken.toml:12: pipeline.workers: an integer in 1..8")
  message(FATAL_ERROR "lfr hil on a broken scenario: ${rc}\n${out}\n${err}")
endif()
