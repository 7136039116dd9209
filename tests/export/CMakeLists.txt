# engine/export: PLY, TUM and COLMAP files read back by parsers of the tests' own (and numpy's where
# python3-numpy is installed); `scr export cloud` and the pose files of `scr localize`; with LibTorch also
# `scr eval --poses-format`, `scr localize --model --out` and the predicted points of a model.
set(EXPORT_TEST_SOURCES export_test.cpp export_cli_test.cpp)
set(EXPORT_TEST_DEPS scr::export scr::eval scr_test_common)
if(SCR_WITH_TORCH)
  list(APPEND EXPORT_TEST_SOURCES export_net_test.cpp)
  list(APPEND EXPORT_TEST_DEPS scr::net)
endif()
scr_add_test(test_export SOURCES ${EXPORT_TEST_SOURCES} DEPS ${EXPORT_TEST_DEPS})
add_dependencies(test_export scr)
