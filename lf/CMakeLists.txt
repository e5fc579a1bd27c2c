lfr_add_room(lf
  SOURCES
    src/camera_frame.cpp
    src/codec.cpp
    src/error.cpp
    src/icosphere.cpp
    src/icosphere_locate.cpp
    src/light_field_file.cpp
    src/parabolic_map.cpp
  PUBLIC_DEPS lfr::platform glm::glm)
