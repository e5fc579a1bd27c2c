# lfr hil over camera.transport "gige": the colour frames through Aravis's fake camera and the
# GigE backend over loopback, 5 % of the packets lost (resent on request), the camera
# unplugged and back: every frame the scene showed accounted for, the resends and the
# reconnect counted, processing resumed, trigger ids stamped from the strobes. With TOF=usb
# the depth comes from the ToF camera emulated on USB (lfr runs itself under umockdev's
# preload library), triggered by the same edges and paired by trigger id; ACCURACY=ON also
# asks the poses to be mostly right (the depth usable), which a sanitizer build is too slow for.
#   -DLFR=<lfr> -DMODELS=<models folder> -DWORK=<dir> [-DTOF=usb] [-DACCURACY=ON]
#   [-DEMULATOR=...]
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_require_data("${MODELS}/duck/duck.obj")
file(MAKE_DIRECTORY "${WORK}")
set(scenario [=[
name = "gige"
duration_s = 4.0
seed = 5
mode = "realtime"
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
transport = "gige"
@TOF_LINE@
[pipeline]
frame_rate_hz = 30.0
latency_budget_ms = 200.0
work_budget_ms = 40.0
workers = 2
[[trajectory]]
object = "duck"
from_s = 0.0
to_s = 2.0
start = [-0.3, 0.0, 5.0, 20.0, 0.0, 0.0]
end = [0.3, 0.1, 5.0, 20.0, 40.0, 0.0]
[[trajectory]]
object = "spot"
from_s = 2.0
to_s = 4.0
start = [0.2, 0.0, 5.5, 0.0, 90.0, 0.0]
end = [-0.2, 0.0, 5.5, 0.0, 120.0, 0.0]
[faults]
packet_loss = 0.05
disconnects = [[1.5, 2.3]]
# Generous: a sanitizer build on a loaded machine reconnects and processes slowly (the
# repository's disconnect scenario holds 2 s).
[thresholds]
resume_within_s = 5.0
conserved = true
]=])
if(TOF STREQUAL "usb")
  set(TOF_LINE "tof = \"usb\"")
else()
  set(TOF_LINE "")
endif()
string(CONFIGURE "${scenario}" scenario @ONLY)
file(WRITE "${WORK}/gige.toml" "${scenario}")
lfr_run(run hil --scenario "${WORK}/gige.toml" --models "${MODELS}" --cache "${WORK}/cache" --json)
lfr_expect_json_true("lfr hil over gige" "${run}" conserved pass)
string(JSON triggered GET "${run}" frames_triggered)
string(JSON processed GET "${run}" processed)
string(JSON requests GET "${run}" gige resend_requests)
string(JSON resent GET "${run}" gige resent_packets)
string(JSON reconnects GET "${run}" gige reconnects)
string(JSON mismatches GET "${run}" gige trigger_mismatches)
if(processed LESS 10 OR requests EQUAL 0 OR resent EQUAL 0 OR reconnects LESS 1)
  message(FATAL_ERROR "lfr hil over gige: frames processed, packets resent and a reconnect "
                      "expected:\n${run}")
endif()
# The camera runs on the trigger's edges, one a frame period (~120 in 4 s; fewer when the
# machine is so loaded that the trigger's thread falls behind), and every frame's trigger id
# is the edge its exposure answered.
if(triggered LESS 30 OR triggered GREATER 125 OR NOT mismatches EQUAL 0)
  message(FATAL_ERROR "lfr hil over gige: ~120 edges and no trigger mismatch expected:\n${run}")
endif()
if(TOF STREQUAL "usb")
  # Every edge made a depth frame; the colour frames found theirs by trigger id, never by time.
  string(JSON sent GET "${run}" tof sent)
  string(JSON pairs GET "${run}" tof pairs)
  string(JSON by_time GET "${run}" tof pairs_by_time)
  if(NOT sent GREATER 50 OR pairs LESS processed OR NOT by_time EQUAL 0)
    message(FATAL_ERROR "lfr hil over gige and usb: depth frames for the edges, every processed "
                        "frame paired by trigger id expected:\n${run}")
  endif()
  if(ACCURACY)
    string(JSON add GET "${run}" add_01d)
    string(JSON accuracy GET "${run}" class_accuracy)
    # Loose, for a loaded machine (0.96 and 1.0 on an idle one): a broken depth gave 0.0.
    if(add LESS 0.3 OR accuracy LESS 0.8)
      message(FATAL_ERROR "lfr hil over gige and usb: poses right with the ToF camera's depth "
                          "expected:\n${run}")
    endif()
  endif()
endif()
