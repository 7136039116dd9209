scr_add_test(test_net SOURCES net_test.cpp python_model_test.cpp DEPS scr::net scr::data scr_test_common ${TORCH_LIBRARIES})
# python_model_test runs scripts/scr_model.py from the source tree.
target_compile_definitions(test_net PRIVATE SCR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
