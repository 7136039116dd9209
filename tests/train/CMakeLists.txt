scr_add_test(test_train SOURCES train_test.cpp DEPS scr::train scr_test_common)
# The run's parts on their own (torch side, like engine/train).
scr_add_test(test_train_parts SOURCES parts_test.cpp DEPS scr::train scr_test_common ${TORCH_LIBRARIES})
