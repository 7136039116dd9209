# The checkpoint set's JSON files (scr::train_config): torch-free, so also without LibTorch and in the sanitizer
# build.
scr_add_test(test_train_config SOURCES train_state_test.cpp DEPS scr::train_config scr_test_common)
if(SCR_WITH_TORCH)
  scr_add_test(test_train SOURCES train_test.cpp DEPS scr::train scr_test_common)
  # The run's parts on their own (torch side, like engine/train).
  scr_add_test(test_train_parts SOURCES parts_test.cpp DEPS scr::train scr_test_common ${TORCH_LIBRARIES})
  # `scr train` itself killed and resumed, SIGTERM, the folder's lock (runs the built binary; compares tensors).
  scr_add_test(test_train_crash SOURCES crash_test.cpp DEPS scr::train scr_test_common ${TORCH_LIBRARIES})
  add_dependencies(test_train_crash scr)
endif()
