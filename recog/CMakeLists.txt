lfr_add_room(recog
  SOURCES
    src/colour_feature.cpp
    src/colour_histogram.cpp
    src/error.cpp
    src/histogram_prestage.cpp
    src/model_file.cpp
    src/octave_pyramid.cpp
    src/paper_forest.cpp
    src/paper_tree.cpp
  PUBLIC_DEPS lfr::platform lfr::lf lfr::hal glm::glm)
