# lfr camera --simulate: the simulated GigE rig through the lfr program, at 1 % packet loss
# with an unplug in the middle: every frame accounted for, every delivered frame intact, one
# reconnect, and the JSON has every figure.
include(${CMAKE_CURRENT_LIST_DIR}/../support/script_checks.cmake)
lfr_run(out camera --simulate --loss 0.01 --frames 120 --unplug-after 40 --unplug-ms 1000 --json)
lfr_expect_json_keys("lfr camera" "${out}" received completed dropped conserved missing_packets
                     resend_requests resent_packets reconnects median_frame_interval_ms popped
                     intact first_frame_after_replug_ms)
string(JSON conserved GET "${out}" conserved)
string(JSON popped GET "${out}" popped)
string(JSON intact GET "${out}" intact)
string(JSON reconnects GET "${out}" reconnects)
string(JSON requests GET "${out}" resend_requests)
string(JSON back GET "${out}" first_frame_after_replug_ms)
# One reconnect (three at most: under a sanitizer or load a slow first frame after it can trip
# the liveness probe again; see gige_camera_test.cpp).
if(NOT conserved OR NOT popped EQUAL intact OR popped LESS 100 OR reconnects LESS 1
   OR reconnects GREATER 3 OR requests EQUAL 0)
  message(FATAL_ERROR "lfr camera --simulate: ${out}")
endif()
# The target is 2 s; a loaded machine gets 5.
message(STATUS "lfr camera --simulate: first frame ${back} ms after the camera came back")
if(back GREATER 5000)
  message(FATAL_ERROR "lfr camera --simulate: first frame ${back} ms after the camera came back")
endif()
