lfr_add_room(lf
  SOURCES
    src/error.cpp
  PUBLIC_DEPS lfr::platform)
