# The installed package works for a consumer project, through CMake and through pkg-config.
# In a cross build the consumer is cross-built with the same toolchain and run under qemu.
foreach(mode cmake pkgconfig)
  add_test(NAME consumer_project_${mode}
    COMMAND ${CMAKE_COMMAND}
      -DLFR_BUILD_DIR=${PROJECT_BINARY_DIR}
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${mode}
      -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/project
      -DEXAMPLE_SOURCE=${PROJECT_SOURCE_DIR}/examples/onboard
      -DGENERATOR=${CMAKE_GENERATOR}
      -DMODE=${mode}
      "-DTOOLCHAIN=${CMAKE_TOOLCHAIN_FILE}"
      "-DEMULATOR=${LFR_EMULATOR}"
      "-DSANITIZE=${LFR_SANITIZE}"
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
  set_tests_properties(consumer_project_${mode} PROPERTIES LABELS consumer TIMEOUT 300)
endforeach()
