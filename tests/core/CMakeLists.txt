scr_add_test(test_core SOURCES core_test.cpp DEPS scr::core scr_test_common)
