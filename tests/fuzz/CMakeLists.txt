# Fuzz targets (libFuzzer), built by the `fuzz` preset with clang; `./lfr.sh fuzz [seconds]`
# runs each one from the seeds that lfr_fuzz_make_seeds writes.
add_executable(lfr_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(lfr_fuzz_make_seeds PRIVATE lfr::hal_sim lfr::lf lfr::recog)

function(lfr_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE lfr::hal lfr::lf lfr::recog)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  lfr_target_warnings(${name} RELAXED)
  set_property(GLOBAL APPEND PROPERTY LFR_FUZZERS ${name})
endfunction()

lfr_add_fuzzer(lfr_fuzz_lf_file lf_file_fuzz.cpp)
lfr_add_fuzzer(lfr_fuzz_model_file model_file_fuzz.cpp)
lfr_add_fuzzer(lfr_fuzz_tof_frame tof_frame_fuzz.cpp)
lfr_add_fuzzer(lfr_fuzz_gvcp_discovery gvcp_discovery_fuzz.cpp)
lfr_add_fuzzer(lfr_fuzz_onboard_config onboard_config_fuzz.cpp)
