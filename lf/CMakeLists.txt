lfr_add_room(lf
  SOURCES
    src/camera_frame.cpp
    src/error.cpp
    src/icosphere.cpp
    src/icosphere_locate.cpp
    src/parabolic_map.cpp
  PUBLIC_DEPS lfr::platform glm::glm)
