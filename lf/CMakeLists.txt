lfr_add_room(lf
  SOURCES
    src/acquisition.cpp
    src/camera_frame.cpp
    src/codec.cpp
    src/cpu_renderer.cpp
    src/depth_pyramid.cpp
    src/error.cpp
    src/icosphere.cpp
    src/icosphere_locate.cpp
    src/light_field_file.cpp
    src/mesh.cpp
    src/mesh_bvh.cpp
    src/mesh_rasteriser.cpp
    src/mesh_renderer.cpp
    src/parabolic_map.cpp
    src/view.cpp
  PUBLIC_DEPS lfr::platform glm::glm)
