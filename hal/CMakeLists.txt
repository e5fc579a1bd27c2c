set(hal_sources
  src/error.cpp
  src/core/buffer_pool.cpp
  src/core/camera_state.cpp
  src/core/debayer.cpp
  src/core/frame.cpp
  src/core/frame_queue.cpp
  src/core/lens.cpp
  src/gige/gvcp_discovery.cpp
  src/gpio/strobe_stamps.cpp
  src/gpio/trigger_book.cpp
  src/sync/depth_registration.cpp
  src/sync/frame_sync.cpp
  src/sync/rgbz_assembler.cpp
  src/tof/tof_decoder.cpp
  src/tof/tof_frame.cpp
  src/tof/tof_stream.cpp)
if(LFR_WITH_ARAVIS)
  # The GigE Vision backend (Aravis 0.8 and its GIO sockets).
  list(APPEND hal_sources src/gige/gige_camera.cpp src/gige/gio_udp.cpp)
  set(hal_private_deps PkgConfig::LFR_ARAVIS)
else()
  list(APPEND hal_sources src/gige/gige_camera_unavailable.cpp)
  set(hal_private_deps "")
endif()
if(LFR_WITH_GPIOD)
  list(APPEND hal_sources src/gpio/gpiod_trigger.cpp)
  list(APPEND hal_private_deps PkgConfig::LFR_GPIOD)
else()
  list(APPEND hal_sources src/gpio/gpiod_trigger_unavailable.cpp)
endif()
if(LFR_WITH_LIBUSB)
  list(APPEND hal_sources src/tof/usb_tof_camera.cpp)
  list(APPEND hal_private_deps PkgConfig::LFR_LIBUSB)
else()
  list(APPEND hal_sources src/tof/usb_tof_camera_unavailable.cpp)
endif()
lfr_add_room(hal
  SOURCES ${hal_sources}
  PUBLIC_DEPS lfr::platform Threads::Threads
  PRIVATE_DEPS ${hal_private_deps})

# Simulation: every simulated device, for the hardware-in-the-loop runner and the tests.
set(hal_sim_sources
  src/sim/simulated_trigger.cpp
  src/sim/still_image_scene.cpp
  src/sim/test_pattern.cpp
  src/sim/tof_simulator.cpp)
set(hal_sim_private_deps "")
if(LFR_WITH_ARAVIS)
  # The simulated GigE camera: Aravis's fake camera behind a relay that gives it loss,
  # restarts and several hosts.
  list(APPEND hal_sim_sources src/sim/gige_simulator.cpp src/sim/gvsp_relay.cpp)
  list(APPEND hal_sim_private_deps PkgConfig::LFR_ARAVIS)
endif()
if(LFR_WITH_UMOCKDEV)
  list(APPEND hal_sim_sources src/sim/emulated_tof_device.cpp)
  list(APPEND hal_sim_private_deps PkgConfig::LFR_UMOCKDEV)
else()
  list(APPEND hal_sim_sources src/sim/emulated_tof_device_unavailable.cpp)
endif()
lfr_add_room(hal_sim KIND sim
  SOURCES ${hal_sim_sources}
  PUBLIC_DEPS lfr::hal
  PRIVATE_DEPS ${hal_sim_private_deps})
