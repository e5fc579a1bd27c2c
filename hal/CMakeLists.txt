lfr_add_room(hal
  SOURCES
    src/error.cpp
  PUBLIC_DEPS lfr::platform)
