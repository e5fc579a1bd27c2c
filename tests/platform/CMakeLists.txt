lfr_add_test(lfr_platform_tests
  SOURCES
    arena_test.cpp
    byte_io_test.cpp
    byte_order_test.cpp
    clock_test.cpp
    crc32c_test.cpp
    named_enum_test.cpp
    expected_test.cpp
    fixed_vector_test.cpp
    large_buffer_test.cpp
    log_test.cpp
    mapped_file_test.cpp
    object_pool_test.cpp
    panic_test.cpp
    ring_buffer_test.cpp
    spsc_queue_test.cpp
    telemetry_test.cpp
    thread_setup_test.cpp
    worker_pool_test.cpp
  LIBS lfr::platform
  LABEL platform)

# Separate executable: the allocation guard replaces the allocator of the whole process.
lfr_add_test(lfr_alloc_guard_tests
  SOURCES
    allocation_guard_test.cpp
    no_allocation_test.cpp
    ../lf/render_no_allocation_test.cpp
    ../recog/matching_no_allocation_test.cpp
    ../recog/two_stage_no_allocation_test.cpp
    ../recog/sift_no_allocation_test.cpp
    ../recog/prestage_no_allocation_test.cpp
    ../recog/pnp_no_allocation_test.cpp
    ../recog/recogniser_no_allocation_test.cpp
    ../recog/pipeline_no_allocation_test.cpp
    ../hal/camera_no_allocation_test.cpp
    ../hal/tof_no_allocation_test.cpp
  LIBS lfr::platform lfr::hal_sim lfr::lf_offline lfr::recog lfr::recog_offline lfr::alloc_guard
  LABEL platform
  # libsquish (the fixtures' block encoder) runs on OpenMP, whose team's threads can make their
  # first allocations late on a loaded machine, inside a guard's window: one thread for it.
  PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
target_include_directories(lfr_alloc_guard_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../lf)
