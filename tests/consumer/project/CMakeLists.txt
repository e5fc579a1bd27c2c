# A tiny program that uses an installed lfr the way a vehicle module would: through
# find_package(lfr CONFIG REQUIRED), or through pkg-config when LFR_CONSUMER_USE_PKGCONFIG;
# it links the runtime libraries alone. A second one uses the `sim` and `offline` components
# the way a hardware-in-the-loop runner or a database builder would.
cmake_minimum_required(VERSION 3.20)
project(lfr_consumer LANGUAGES CXX)

option(LFR_CONSUMER_USE_PKGCONFIG "Find lfr through lfr.pc instead of its CMake package" OFF)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

add_executable(lfr_consumer main.cpp)
add_executable(lfr_consumer_sim_offline sim_offline_main.cpp)
if(LFR_CONSUMER_USE_PKGCONFIG)
  if(LFR_CONSUMER_PC_DIR)
    set(ENV{PKG_CONFIG_PATH} "${LFR_CONSUMER_PC_DIR}")
  endif()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LFR REQUIRED IMPORTED_TARGET lfr)
  target_link_libraries(lfr_consumer PRIVATE PkgConfig::LFR)
  pkg_check_modules(LFR_MORE REQUIRED IMPORTED_TARGET lfr-sim lfr-offline)
  target_link_libraries(lfr_consumer_sim_offline PRIVATE PkgConfig::LFR_MORE)
else()
  find_package(lfr 0.1 CONFIG REQUIRED COMPONENTS sim offline)
  target_link_libraries(lfr_consumer PRIVATE lfr::platform lfr::hal lfr::lf lfr::recog)
  target_link_libraries(lfr_consumer_sim_offline PRIVATE lfr::hal_sim lfr::lf_offline)
endif()
