lfr_add_test(lfr_hal_tests
  SOURCES
    error_test.cpp
    tof_decoder_test.cpp
    tof_frame_test.cpp
    tof_stream_test.cpp
  LIBS lfr::hal
  LABEL hal)
