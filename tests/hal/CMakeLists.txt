lfr_add_test(lfr_hal_tests
  SOURCES
    camera_state_test.cpp
    debayer_test.cpp
    depth_registration_test.cpp
    error_test.cpp
    frame_queue_test.cpp
    frame_sync_test.cpp
    test_pattern_test.cpp
    tof_decoder_test.cpp
    tof_frame_test.cpp
    tof_stream_test.cpp
    trigger_test.cpp
  LIBS lfr::hal
  LABEL hal)

if(LFR_WITH_ARAVIS)
  # The GigE backend against the simulated camera over loopback. One at a time: every
  # simulator takes the GigE Vision control port (3956) on 127.0.0.1 and 127.0.0.2.
  lfr_add_test(lfr_gige_tests
    SOURCES gige_camera_test.cpp
    LIBS lfr::hal lfr::alloc_guard
    LABEL hal
    PROPERTIES RESOURCE_LOCK gige_loopback TIMEOUT 300)
endif()
