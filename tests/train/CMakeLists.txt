scr_add_test(test_train SOURCES train_test.cpp DEPS scr::train scr_test_common)
# The run's parts on their own (torch side, like engine/train).
scr_add_test(test_train_parts SOURCES parts_test.cpp DEPS scr::train scr_test_common ${TORCH_LIBRARIES})
# `scr train` itself killed and resumed, SIGTERM, the folder's lock (runs the built binary; compares tensors).
scr_add_test(test_train_crash SOURCES crash_test.cpp DEPS scr::train scr_test_common ${TORCH_LIBRARIES})
add_dependencies(test_train_crash scr)
