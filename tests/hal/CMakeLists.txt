lfr_add_test(lfr_hal_tests SOURCES error_test.cpp LIBS lfr::hal LABEL hal)
