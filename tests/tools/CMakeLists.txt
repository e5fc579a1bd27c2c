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

lfr_cli_test(help ARGS --help RC 0 REGEX "Usage: lfr.*--version")
lfr_cli_test(no_arguments_prints_help ARGS "" RC 0 REGEX "Usage: lfr")
lfr_cli_test(version ARGS --version RC 0
  REGEX "lfr ${PROJECT_VERSION}\ngit revision: [^\n]+.*build type: +${CMAKE_BUILD_TYPE}.*parts: +gles=(on|off) aravis=(on|off) libusb=(on|off) gpiod=(on|off) tools=on")
lfr_cli_test(version_json ARGS "--version --json" RC 0
  JSON_KEYS "version;git_revision;build_type;target;compiler;parts")
lfr_cli_test(unknown_option_is_a_usage_error ARGS --no-such-option RC 109
  REGEX "no-such-option")
lfr_cli_test(json_alone_is_a_usage_error ARGS --json RC 2 REGEX "--json needs")
