lfr_add_test(lfr_tools_tests SOURCES codec_test.cpp debayer_oracle_test.cpp pnp_oracle_test.cpp
  pose_scene_test.cpp
  LIBS lfr_tools lfr::hal opencv_calib3d opencv_core LABEL tools)

# The lfr program behaves as documented: help, version (text and JSON), clear usage errors.
function(lfr_cli_test name)
  cmake_parse_arguments(ARG "" "RC;REGEX" "ARGS;JSON_KEYS" ${ARGN})
  add_test(NAME cli_${name}
    COMMAND ${CMAKE_COMMAND}
      -DPROGRAM=$<TARGET_FILE:lfr>
      "-DARGS=${ARG_ARGS}"
      -DEXPECT_RC=${ARG_RC}
      "-DEXPECT_REGEX=${ARG_REGEX}"
      "-DJSON_KEYS=${ARG_JSON_KEYS}"
      "-DEMULATOR=${LFR_EMULATOR}"
      -P ${PROJECT_SOURCE_DIR}/tests/support/expect_run.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS cli ENVIRONMENT "${LFR_TEST_ENVIRONMENT}")
endfunction()

# A test that runs tests/tools/<SCRIPT>.cmake against lfr, with each of DEFINES as a -D
# option. DATA: it reads ../shared/data, and skips where that is missing (fails in CI).
function(lfr_script_test name)
  cmake_parse_arguments(ARG "DATA" "SCRIPT;TIMEOUT" "DEFINES" ${ARGN})
  set(defines)
  foreach(define IN LISTS ARG_DEFINES)
    list(APPEND defines "-D${define}")
  endforeach()
  add_test(NAME cli_${name}
    COMMAND ${CMAKE_COMMAND} -DLFR=$<TARGET_FILE:lfr> "-DEMULATOR=${LFR_EMULATOR}" ${defines}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_SCRIPT}.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS cli ENVIRONMENT "${LFR_TEST_ENVIRONMENT}")
  if(ARG_TIMEOUT)
    set_tests_properties(cli_${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT})
  endif()
  if(ARG_DATA)
    set_tests_properties(cli_${name} PROPERTIES
      SKIP_REGULAR_EXPRESSION "SKIPPED: test data missing")
  endif()
endfunction()

lfr_cli_test(help ARGS --help RC 0 REGEX "Usage: lfr.*--version")
lfr_cli_test(no_arguments_prints_help ARGS "" RC 0 REGEX "Usage: lfr")
lfr_cli_test(version ARGS --version RC 0
  REGEX "lfr ${PROJECT_VERSION}\ngit revision: [^\n]+.*build type: +${CMAKE_BUILD_TYPE}.*parts: +gles=(on|off) aravis=(on|off) libusb=(on|off) gpiod=(on|off) umockdev=(on|off) tools=on")
lfr_cli_test(version_json ARGS "--version --json" RC 0
  JSON_KEYS "version;git_revision;build_type;target;compiler;parts")
lfr_cli_test(unknown_option_is_a_usage_error ARGS --no-such-option RC 2
  REGEX "no-such-option")
lfr_cli_test(json_alone_is_a_usage_error ARGS --json RC 2 REGEX "--json needs")

lfr_cli_test(acquire_needs_a_model ARGS "acquire --out x.lf" RC 2 REGEX "--model is required")
lfr_cli_test(acquire_refuses_odd_camera_counts
  ARGS "acquire --model ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --cameras 100 --out x.lf"
  RC 2 REGEX "--cameras: must be one of")
lfr_cli_test(acquire_reports_unloadable_models
  ARGS "acquire --model ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt --out x.lf" RC 1
  REGEX "lfr acquire: cannot load")
lfr_cli_test(inspect_reports_bad_files ARGS "inspect --lf ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt"
  RC 1 REGEX "not a light field file")

# Every sample model in ../shared/data/models goes through lfr acquire and lfr inspect.
set(LFR_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Test and benchmark data")
target_compile_definitions(lfr_tools_tests PRIVATE "LFR_DATA_DIR=\"${LFR_DATA_DIR}\"")
if(LFR_WITH_GLES)
  # GLES and CPU renderers on every sample model (on llvmpipe in CI).
  lfr_add_test(lfr_gles_parity_tests SOURCES gles_model_parity_test.cpp
    LIBS lfr_tools LABEL lf)
  target_include_directories(lfr_gles_parity_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/lf)
  target_compile_definitions(lfr_gles_parity_tests PRIVATE "LFR_DATA_DIR=\"${LFR_DATA_DIR}\"")
endif()
set(sample_models
  banana/banana.obj
  cup/textured-0008192.obj
  duck/duck.obj
  pan/pan_tefal.obj
  spot/spot_triangulated.obj
  ycb_banana/textured_simple_reoriented.obj
  ycb_scissors/textured_simple_reoriented.obj)
foreach(model IN LISTS sample_models)
  get_filename_component(dir "${model}" DIRECTORY)
  lfr_script_test(acquire_model_${dir} SCRIPT acquire_model DATA TIMEOUT 300
    DEFINES "MODEL=${LFR_DATA_DIR}/models/${model}" "OUT=${CMAKE_CURRENT_BINARY_DIR}/${dir}.lf")
endforeach()

# Rendering, quality and benchmark commands on a small synthetic-free light field made by
# the acquire test of the duck (tests run in any order, so this one makes its own).
lfr_script_test(bench_render SCRIPT bench_render DATA TIMEOUT 300
  DEFINES "MODEL=${LFR_DATA_DIR}/models/duck/duck.obj" "OUT=${CMAKE_CURRENT_BINARY_DIR}/bench_duck.lf")
lfr_script_test(render_backends SCRIPT render_backends DATA TIMEOUT 300
  DEFINES "MODEL=${LFR_DATA_DIR}/models/duck/duck.obj" "OUT=${CMAKE_CURRENT_BINARY_DIR}/backends_duck"
          "GLES=${LFR_WITH_GLES}")
# The recogniser's database from light fields.
lfr_script_test(train_models SCRIPT train_models DATA TIMEOUT 300
  DEFINES "DUCK=${LFR_DATA_DIR}/models/duck/duck.obj" "SPOT=${LFR_DATA_DIR}/models/spot/spot_triangulated.obj"
          "WORK=${CMAKE_CURRENT_BINARY_DIR}/train")
# Class and pose from camera frames: lfr pose and lfr eval pose.
lfr_script_test(pose_models SCRIPT pose_models DATA TIMEOUT 600
  DEFINES "DUCK=${LFR_DATA_DIR}/models/duck/duck.obj" "SPOT=${LFR_DATA_DIR}/models/spot/spot_triangulated.obj"
          "WORK=${CMAKE_CURRENT_BINARY_DIR}/pose")
# The HIL runner: the repository's scenarios read, a faulted run accounted for.
lfr_script_test(hil_scenarios SCRIPT hil_scenarios DATA TIMEOUT 600
  DEFINES "MODELS=${LFR_DATA_DIR}/models" "SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios"
          "WORK=${CMAKE_CURRENT_BINARY_DIR}/hil")
# The duck from behind: the initial poses' twins find its side (and without them it is not).
lfr_script_test(hil_twins SCRIPT hil_twins DATA TIMEOUT 600
  DEFINES "MODELS=${LFR_DATA_DIR}/models" "WORK=${CMAKE_CURRENT_BINARY_DIR}/hil_twins")
# The HIL over the simulated GigE camera (one at a time with the GigE tests: the loopback
# addresses' control port).
if(LFR_WITH_ARAVIS)
  lfr_script_test(hil_gige SCRIPT hil_gige DATA TIMEOUT 600
    DEFINES "MODELS=${LFR_DATA_DIR}/models" "WORK=${CMAKE_CURRENT_BINARY_DIR}/hil_gige")
  set_tests_properties(cli_hil_gige PROPERTIES RESOURCE_LOCK gige_loopback)
  # The depth over the emulated USB ToF camera too (umockdev's preload library is x86-64's:
  # not under an emulator).
  if(LFR_WITH_UMOCKDEV AND LFR_WITH_LIBUSB AND NOT CMAKE_CROSSCOMPILING_EMULATOR)
    if(LFR_SANITIZE)
      set(LFR_HIL_ACCURACY OFF)
    else()
      set(LFR_HIL_ACCURACY ON)
    endif()
    lfr_script_test(hil_tof SCRIPT hil_gige DATA TIMEOUT 600
      DEFINES "MODELS=${LFR_DATA_DIR}/models" "WORK=${CMAKE_CURRENT_BINARY_DIR}/hil_tof"
              "TOF=usb" "ACCURACY=${LFR_HIL_ACCURACY}")
    set_tests_properties(cli_hil_tof PROPERTIES RESOURCE_LOCK gige_loopback)
  endif()
endif()
# The soak shortened: a few thousand frames (fewer under the sanitizers and qemu).
if(LFR_SANITIZE OR CMAKE_CROSSCOMPILING_EMULATOR)
  set(LFR_SOAK_FRAMES 300)
else()
  set(LFR_SOAK_FRAMES 2000)
endif()
lfr_script_test(hil_soak SCRIPT hil_soak DATA TIMEOUT 900
  DEFINES "MODELS=${LFR_DATA_DIR}/models" "SCENARIOS=${PROJECT_SOURCE_DIR}/scenarios"
          "WORK=${CMAKE_CURRENT_BINARY_DIR}/soak" "FRAMES=${LFR_SOAK_FRAMES}")
lfr_cli_test(pose_needs_intrinsics ARGS "pose --db /dev/null --lf /dev/null --image /dev/null" RC 2
  REGEX "--K is required")
lfr_cli_test(pose_refuses_bad_rois
  ARGS "pose --db /dev/null --lf /dev/null --image /dev/null --K 1,1,0,0 --roi 1,2,0,4" RC 2
  REGEX "--roi: must be x,y,w,h")
lfr_cli_test(eval_pose_refuses_big_occlusion ARGS "eval pose --models x --occlusion 0.95" RC 2
  REGEX "--occlusion")
lfr_cli_test(eval_pose_reports_missing_models ARGS "eval pose --models /nonexistent --cache /tmp" RC 1
  REGEX "neither a mesh")
lfr_cli_test(train_needs_light_fields ARGS "train --out x.lfm" RC 2 REGEX "--lf is required")
lfr_cli_test(train_reports_missing_files ARGS "train --lf /nonexistent.lf --out x.lfm" RC 2
  REGEX "File does not exist")
lfr_cli_test(train_refuses_zero_views ARGS "train --lf /dev/null --views 0 --out x.lfm" RC 2
  REGEX "--views")
lfr_cli_test(render_refuses_bad_backends ARGS "render --lf x.lf --backend vulkan --out x.png" RC 2
  REGEX "--backend")
lfr_cli_test(render_refuses_bad_sizes ARGS "render --lf x.lf --size 12 --out x.png" RC 2
  REGEX "--size: must be WIDTHxHEIGHT")
lfr_cli_test(render_refuses_unknown_modes ARGS "render --lf x.lf --mode slow --out x.png" RC 2
  REGEX "--mode: must be one of naive, paper, fast, warp .not 'slow'")
lfr_cli_test(render_refuses_bad_poses ARGS "render --lf x.lf --pose 1,2,3 --out x.png" RC 2
  REGEX "--pose: must be rx,ry,rz,tx,ty,tz")
lfr_cli_test(render_refuses_non_positive_focal_lengths
  ARGS "render --lf x.lf --K -100,100,64,64 --out x.png" RC 2 REGEX "--K: must be fx,fy,cx,cy")
lfr_cli_test(acquire_refuses_unknown_codecs
  ARGS "acquire --model x.obj --codec etc2 --out x.lf" RC 2
  REGEX "--codec: must be one of raw, dxt3, bc1_bc4, etc2_eac")
lfr_cli_test(render_reports_missing_files ARGS "render --lf /nonexistent.lf --out x.png" RC 1
  REGEX "could not be opened")
lfr_cli_test(bench_needs_a_subcommand ARGS "bench" RC 2 REGEX "subcommand")
lfr_script_test(acquire_ply_with_vertex_colours SCRIPT acquire_ply
  DEFINES "WORK=${CMAKE_CURRENT_BINARY_DIR}/ply")

# The pre-stage evaluation on COIL-100.
lfr_script_test(eval_coil_table1 SCRIPT eval_coil DATA TIMEOUT 600
  DEFINES "DIR=${LFR_DATA_DIR}/coil-100")
lfr_cli_test(eval_reports_missing_folders ARGS "eval coil --dir /nonexistent" RC 1
  REGEX "not a folder")
lfr_cli_test(eval_refuses_unknown_methods ARGS "eval coil --dir . --method magic" RC 2
  REGEX "--method: magic not in")
lfr_cli_test(eval_needs_a_subcommand ARGS "eval" RC 2 REGEX "subcommand")

# SIFT against the references and OpenCV.
lfr_script_test(eval_sift SCRIPT eval_sift DATA TIMEOUT 600
  DEFINES "DIR=${LFR_DATA_DIR}/sift" "WORK=${CMAKE_CURRENT_BINARY_DIR}/eval_sift")
lfr_script_test(bench_sift SCRIPT bench_sift DATA TIMEOUT 300
  DEFINES "IMAGE=${LFR_DATA_DIR}/sift/graf1.png")
lfr_script_test(eval_coil_sift_stages SCRIPT eval_coil_sift DATA TIMEOUT 600
  DEFINES "DIR=${LFR_DATA_DIR}/coil-100" "WORK=${CMAKE_CURRENT_BINARY_DIR}/eval_coil_sift")
lfr_cli_test(eval_coil_sift_needs_sparse_heldout
  ARGS "eval coil --dir . --stage full --config table1" RC 2
  REGEX "needs --config every35 or every90 and --protocol heldout")
lfr_cli_test(eval_sift_reports_missing_files ARGS "eval sift --dir /nonexistent" RC 1
  REGEX "box.pgm is missing")
lfr_cli_test(bench_sift_reports_unreadable_images ARGS "bench sift --image /nonexistent.png" RC 1
  REGEX "cannot read")
lfr_cli_test(bench_sift_refuses_bad_sizes ARGS "bench sift --image x.png --size 4x4" RC 2
  REGEX "--size: must be WIDTHxHEIGHT")

# ... and on a full 100-object folder.
add_executable(lfr_make_coil_folder make_coil_folder.cpp)
target_link_libraries(lfr_make_coil_folder PRIVATE opencv_core opencv_imgcodecs)
lfr_target_warnings(lfr_make_coil_folder RELAXED)
lfr_script_test(eval_coil_100_objects SCRIPT eval_coil_100 TIMEOUT 600
  DEFINES "MAKE_FOLDER=$<TARGET_FILE:lfr_make_coil_folder>" "DIR=${CMAKE_CURRENT_BINARY_DIR}/coil100")
lfr_script_test(eval_coil_topk_over_rows SCRIPT eval_coil_topk_rows TIMEOUT 600
  DEFINES "MAKE_FOLDER=$<TARGET_FILE:lfr_make_coil_folder>" "DIR=${CMAKE_CURRENT_BINARY_DIR}/coil12")

# The simulated GigE rig through lfr camera (takes the GigE Vision port: one at a time).
if(LFR_WITH_ARAVIS)
  lfr_script_test(camera_simulated SCRIPT camera_simulated TIMEOUT 120)
  set_tests_properties(cli_camera_simulated PROPERTIES RESOURCE_LOCK gige_loopback)
  lfr_script_test(camera_image SCRIPT camera_image DATA TIMEOUT 120
    DEFINES "IMAGE=${LFR_DATA_DIR}/sift/graf1.png" "OUT=${CMAKE_CURRENT_BINARY_DIR}/camera_last.png")
  set_tests_properties(cli_camera_image PROPERTIES RESOURCE_LOCK gige_loopback)
endif()
lfr_cli_test(camera_image_needs_simulate ARGS "camera --device 10.0.0.9 --image x.png" RC 2
  REGEX "--image needs --simulate")
lfr_cli_test(camera_needs_a_device_or_simulate ARGS "camera" RC 2 REGEX "--device ADDRESS or --simulate")
lfr_cli_test(camera_refuses_bad_formats ARGS "camera --simulate --format yuv" RC 2 REGEX "--format: must be one of mono8, mono16, rgb8, bgr8, bayer_rg8")
lfr_cli_test(camera_loss_needs_simulate ARGS "camera --device 10.0.0.9 --loss 0.1" RC 2 REGEX "need --simulate")
