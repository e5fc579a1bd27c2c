lfr_add_test(lfr_recog_tests SOURCES error_test.cpp LIBS lfr::recog LABEL recog)
