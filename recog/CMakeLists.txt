lfr_add_room(recog
  SOURCES
    src/colour_feature.cpp
    src/colour_histogram.cpp
    src/descriptor_database.cpp
    src/error.cpp
    src/gaussian_filter.cpp
    src/histogram_prestage.cpp
    src/model_file.cpp
    src/octave_pyramid.cpp
    src/paper_forest.cpp
    src/paper_tree.cpp
    src/pose_clusters.cpp
    src/sift.cpp
    src/sift_descriptor.cpp
    src/sift_extrema.cpp
    src/vote_fallback.cpp
  PUBLIC_DEPS lfr::platform lfr::lf lfr::hal glm::glm)
