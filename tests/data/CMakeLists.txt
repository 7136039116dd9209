scr_add_test(test_data SOURCES compact_test.cpp files_test.cpp scene_test.cpp real_data_test.cpp synth_test.cpp bad_input_test.cpp layout_test.cpp DEPS scr::data scr_test_common)
