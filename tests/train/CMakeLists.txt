scr_add_test(test_train SOURCES train_test.cpp DEPS scr::train scr_test_common)
