lfr_add_test(lfr_hal_tests
  SOURCES
    camera_state_test.cpp
    debayer_test.cpp
    depth_registration_test.cpp
    named_enums_test.cpp
    frame_queue_test.cpp
    frame_sync_test.cpp
    gvcp_discovery_test.cpp
    still_image_scene_test.cpp
    strobe_stamps_test.cpp
    test_pattern_test.cpp
    tof_decoder_test.cpp
    tof_frame_test.cpp
    tof_stream_test.cpp
    trigger_test.cpp
  LIBS lfr::hal_sim
  LABEL hal)

# RGBz frames from two cameras (scripted ones, so that timing and loss are the test's).
lfr_add_test(lfr_rgbz_tests
  SOURCES rgbz_assembler_test.cpp scripted_camera.cpp
  LIBS lfr::hal_sim lfr::alloc_guard
  LABEL hal)

if(LFR_WITH_ARAVIS)
  # The GigE backend against the simulated camera over loopback. One at a time: every
  # simulator takes the GigE Vision control port (3956) on 127.0.0.1 and 127.0.0.2.
  lfr_add_test(lfr_gige_tests
    SOURCES gige_camera_test.cpp
    LIBS lfr::hal_sim lfr::alloc_guard
    LABEL hal
    PROPERTIES RESOURCE_LOCK gige_loopback TIMEOUT 300)
endif()

# The USB ToF backend through libusb against a device emulated by umockdev (lfr::hal_sim's
# EmulatedTofDevice): the tests run with umockdev's preload library (what umockdev-wrapper
# sets), which lets the test answer the emulated device node's ioctls.
# By hand: umockdev-wrapper build/<preset>/tests/hal/lfr_usb_tests
if(LFR_WITH_LIBUSB AND LFR_WITH_UMOCKDEV)
  lfr_add_test(lfr_usb_tests
    SOURCES usb_tof_camera_test.cpp
    LIBS lfr::hal_sim lfr::alloc_guard
    LABEL hal
    # (The preload library then comes before ASan's runtime, which sanitizer_options.cpp allows.)
    PROPERTIES TIMEOUT 120 ENVIRONMENT "LD_PRELOAD=libumockdev-preload.so.0")
elseif(LFR_WITH_LIBUSB)
  message(STATUS "lfr: the USB backend's tests need umockdev (umockdev libumockdev-dev): not built")
endif()
