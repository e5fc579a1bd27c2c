lfr_add_room(platform
  SOURCES
    src/arena.cpp
    src/crc32c.cpp
    src/error.cpp
    src/large_buffer.cpp
    src/latency_histogram.cpp
    src/log.cpp
    src/mapped_file.cpp
    src/panic.cpp
    src/simulated_clock.cpp
    src/steady_clock.cpp
    src/thread_setup.cpp
    src/worker_pool.cpp
  PUBLIC_DEPS Threads::Threads)
# The generated build_config.hpp sits beside the room's own headers.
target_include_directories(lfr_platform PUBLIC
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>)
