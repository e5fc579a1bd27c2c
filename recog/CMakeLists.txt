lfr_add_room(recog
  SOURCES
    src/error.cpp
  PUBLIC_DEPS lfr::platform lfr::lf lfr::hal)
