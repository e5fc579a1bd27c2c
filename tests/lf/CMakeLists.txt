lfr_add_test(lfr_lf_tests
  SOURCES
    named_enums_test.cpp
    acquisition_test.cpp
    block_texels_test.cpp
    cpu_renderer_test.cpp
    depth_pyramid_test.cpp
    egl_context_test.cpp
    icosphere_test.cpp
    light_field_file_test.cpp
    mesh_rasteriser_test.cpp
    mesh_test.cpp
    parabolic_map_test.cpp
    prepared_light_field_test.cpp
    view_comparison_test.cpp
    warp_depth_cache_test.cpp
    warp_levels_test.cpp
  LIBS lfr::lf_offline
  LABEL lf)
# warp_depth_cache_test.cpp tests a class internal to lf (lf/src/render).
target_include_directories(lfr_lf_tests PRIVATE ${PROJECT_SOURCE_DIR}/lf/src)

if(LFR_WITH_GLES)
  # Raw GL calls of their own (framebuffers, readback) around the room's programs.
  lfr_add_test(lfr_gl_tests
    SOURCES etc_blocks_gl_test.cpp gl_program_test.cpp gles_renderer_test.cpp
    LIBS lfr::lf_offline PkgConfig::LFR_GLES
    LABEL lf)
endif()
