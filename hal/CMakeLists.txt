lfr_add_room(hal
  SOURCES
    src/buffer_pool.cpp
    src/error.cpp
    src/frame.cpp
    src/lens.cpp
    src/tof_decoder.cpp
    src/tof_frame.cpp
    src/tof_simulator.cpp
    src/tof_stream.cpp
  PUBLIC_DEPS lfr::platform)
