lfr_add_test(lfr_lf_tests
  SOURCES
    error_test.cpp
    acquisition_test.cpp
    cpu_renderer_test.cpp
    depth_pyramid_test.cpp
    icosphere_test.cpp
    light_field_file_test.cpp
    mesh_rasteriser_test.cpp
    mesh_test.cpp
    parabolic_map_test.cpp
  LIBS lfr::lf
  LABEL lf)
