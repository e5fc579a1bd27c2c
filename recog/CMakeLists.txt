lfr_add_room(recog
  SOURCES
    src/error.cpp
    src/prestage/colour_feature.cpp
    src/prestage/colour_histogram.cpp
    src/prestage/histogram_prestage.cpp
    src/prestage/paper_forest.cpp
    src/prestage/paper_tree.cpp
    src/sift/gaussian_filter.cpp
    src/sift/octave_pyramid.cpp
    src/sift/sift.cpp
    src/sift/sift_descriptor.cpp
    src/sift/sift_extrema.cpp
    src/match/descriptor_database.cpp
    src/match/model_file.cpp
    src/match/model_records.cpp
    src/match/pose_clusters.cpp
    src/match/two_stage_classifier.cpp
    src/match/vote_fallback.cpp
    src/pose/contour_alignment.cpp
    src/pose/depth_alignment.cpp
    src/pose/observed_points.cpp
    src/pose/p3p.cpp
    src/pose/pnp_ransac.cpp
    src/pose/pose_refine.cpp
    src/pose/frame_crop.cpp
    src/pose/object_finder.cpp
    src/pose/pose_refiner.cpp
    src/pose/recogniser.cpp
    src/pose/surface_model.cpp
    src/pose/view_placement.cpp
    src/pose/view_synthesiser.cpp
    src/database/object_database.cpp
    src/database/object_database_file.cpp
    src/onboard/onboard.cpp
    src/onboard/onboard_config.cpp
    src/pipeline/frame_processor.cpp
    src/pipeline/pipeline.cpp
    src/pipeline/stage_budgets.cpp
  PUBLIC_DEPS lfr::platform lfr::lf lfr::hal glm::glm)

# Offline: training the recogniser's database from light fields (lfr train). The lfr program
# and the tests link it; the onboard module never does.
lfr_add_room(recog_offline KIND offline
  SOURCES src/offline/object_trainer.cpp
  PUBLIC_DEPS lfr::recog lfr::lf)

# The onboard configuration's parser: toml++, header-only (Debian's libtomlplusplus-dev), kept
# out of the public headers, so the package's users need none of it.
find_path(LFR_TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
target_include_directories(lfr_recog SYSTEM PRIVATE ${LFR_TOMLPP_INCLUDE_DIR})
