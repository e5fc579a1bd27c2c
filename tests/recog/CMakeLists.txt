lfr_add_test(lfr_recog_tests
  SOURCES
    named_enums_test.cpp
    colour_feature_test.cpp
    octave_pyramid_test.cpp
    histogram_prestage_test.cpp
    model_file_test.cpp
    object_database_test.cpp
    paper_tree_test.cpp
    sift_test.cpp
    descriptor_database_test.cpp
    pose_clusters_test.cpp
    two_stage_classifier_test.cpp
    vote_fallback_test.cpp
    pnp_test.cpp
    pipeline_test.cpp
    onboard_config_test.cpp
  LIBS lfr::recog
  LABEL recog)
target_include_directories(lfr_recog_tests PRIVATE ${PROJECT_SOURCE_DIR}/recog/src)

# Training the object database from light fields (offline).
lfr_add_test(lfr_recog_offline_tests
  SOURCES object_trainer_test.cpp recogniser_test.cpp depth_alignment_test.cpp
    object_finder_test.cpp frame_crop_test.cpp onboard_test.cpp
  LIBS lfr::recog_offline lfr::lf_offline
  LABEL recog)
target_include_directories(lfr_recog_offline_tests PRIVATE ${PROJECT_SOURCE_DIR}/recog/src)
