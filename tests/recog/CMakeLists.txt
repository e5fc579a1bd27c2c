lfr_add_test(lfr_recog_tests
  SOURCES
    named_enums_test.cpp
    colour_feature_test.cpp
    octave_pyramid_test.cpp
    histogram_prestage_test.cpp
    model_file_test.cpp
    paper_tree_test.cpp
    sift_test.cpp
    descriptor_database_test.cpp
    pose_clusters_test.cpp
    vote_fallback_test.cpp
  LIBS lfr::recog
  LABEL recog)
