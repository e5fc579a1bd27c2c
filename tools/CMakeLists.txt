# The offline tools: a library of the pieces the lfr program and its tests share, and the
# lfr command-line program.
add_library(lfr_tools STATIC
  src/cli_options.cpp
  src/cli_values.cpp
  src/coil_dataset.cpp
  src/coil_sift_eval.cpp
  src/contact_sheet.cpp
  src/eval_objects.cpp
  src/hil_gige.cpp
  src/hil_report.cpp
  src/hil_run.cpp
  src/hil_scenario.cpp
  src/median.cpp
  src/mesh_loader.cpp
  src/model_cache.cpp
  src/pose_error.cpp
  src/pose_scene.cpp
  src/prestage_configs.cpp
  src/progress_bar.cpp
  src/recogniser_setup.cpp
  src/render_backend.cpp
  src/resident_memory.cpp
  src/sift_runs.cpp)
target_include_directories(lfr_tools PUBLIC src)
# The HIL scenarios are read with recog's TOML reader (recog/src/onboard/toml_section.hpp).
target_include_directories(lfr_tools PRIVATE ${PROJECT_SOURCE_DIR}/recog/src)
target_include_directories(lfr_tools SYSTEM PRIVATE ${LFR_TOMLPP_INCLUDE_DIR})
target_link_libraries(lfr_tools PUBLIC
  lfr::platform lfr::hal lfr::hal_sim lfr::lf lfr::lf_offline lfr::recog lfr::recog_offline
  assimp::assimp opencv_core opencv_imgproc opencv_imgcodecs opencv_features2d CLI11::CLI11
  nlohmann_json::nlohmann_json)
lfr_target_warnings(lfr_tools)

set(git_revision_cpp "${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp")
add_custom_target(lfr_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_revision_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/LfrGitRevision.cmake
  BYPRODUCTS ${git_revision_cpp}
  COMMENT "Reading the git revision"
  VERBATIM)

add_executable(lfr
  src/acquire_command.cpp
  src/bench_render_command.cpp
  src/bench_sift_command.cpp
  src/camera_command.cpp
  src/command.cpp
  src/eval_coil_command.cpp
  src/eval_pose_command.cpp
  src/eval_sift_command.cpp
  src/hil_command.cpp
  src/umockdev_preload.cpp
  src/inspect_command.cpp
  src/main.cpp
  src/lf_quality_command.cpp
  src/pose_command.cpp
  src/render_command.cpp
  src/train_command.cpp
  src/version.cpp
  ${git_revision_cpp})
add_dependencies(lfr lfr_git_revision)
# The program's sources as two unity translation units where compiling them costs most (the
# sanitizer, cross and minimal presets): each includes CLI11, nlohmann-json and OpenCV, which
# take longer to compile than the source itself. Off by default, since clang-tidy reads the
# per-file compile commands of the release build.
option(LFR_UNITY_TOOLS "Compile the offline library and the lfr program as unity translation units" OFF)
if(LFR_UNITY_TOOLS)
  set_target_properties(lfr_tools PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  set_target_properties(lfr PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  set_source_files_properties(${git_revision_cpp} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
target_link_libraries(lfr PRIVATE
  lfr_tools lfr::hal lfr::hal_sim lfr::recog
  CLI11::CLI11 nlohmann_json::nlohmann_json)
lfr_target_warnings(lfr)
install(TARGETS lfr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
