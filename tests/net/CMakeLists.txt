# model.json's plain data (scr::net_config): torch-free, so also without LibTorch and in the sanitizer build.
scr_add_test(test_net_config SOURCES model_config_test.cpp DEPS scr::net_config scr_test_common)
if(SCR_WITH_TORCH)
  scr_add_test(test_net SOURCES net_test.cpp python_model_test.cpp DEPS scr::net scr::data scr_test_common
    ${TORCH_LIBRARIES})
  # python_model_test runs scripts/scr_model.py from the source tree.
  target_compile_definitions(test_net PRIVATE SCR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
