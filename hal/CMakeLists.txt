set(hal_sources
  src/buffer_pool.cpp
  src/camera_state.cpp
  src/debayer.cpp
  src/depth_registration.cpp
  src/error.cpp
  src/frame.cpp
  src/frame_queue.cpp
  src/frame_sync.cpp
  src/gvcp_discovery.cpp
  src/lens.cpp
  src/rgbz_assembler.cpp
  src/simulated_trigger.cpp
  src/still_image_scene.cpp
  src/test_pattern.cpp
  src/tof_decoder.cpp
  src/tof_frame.cpp
  src/tof_simulator.cpp
  src/tof_stream.cpp
  src/trigger_book.cpp)
if(LFR_WITH_ARAVIS)
  # The GigE Vision backend and its simulated camera (Aravis 0.8 and its GIO sockets).
  list(APPEND hal_sources src/gige_camera.cpp src/gige_simulator.cpp src/gio_udp.cpp
    src/gvsp_relay.cpp)
  set(hal_private_deps PkgConfig::LFR_ARAVIS)
else()
  list(APPEND hal_sources src/gige_camera_unavailable.cpp)
  set(hal_private_deps "")
endif()
if(LFR_WITH_GPIOD)
  list(APPEND hal_sources src/gpiod_trigger.cpp)
  list(APPEND hal_private_deps PkgConfig::LFR_GPIOD)
else()
  list(APPEND hal_sources src/gpiod_trigger_unavailable.cpp)
endif()
if(LFR_WITH_LIBUSB)
  list(APPEND hal_sources src/usb_tof_camera.cpp)
  list(APPEND hal_private_deps PkgConfig::LFR_LIBUSB)
else()
  list(APPEND hal_sources src/usb_tof_camera_unavailable.cpp)
endif()
lfr_add_room(hal
  SOURCES ${hal_sources}
  PUBLIC_DEPS lfr::platform Threads::Threads
  PRIVATE_DEPS ${hal_private_deps})
