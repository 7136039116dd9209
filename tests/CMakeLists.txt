# Tests: GoogleTest through ctest, one executable per module, cases named module.case.
# Real 7-Scenes frames come from $SCR_TEST_DATA (CI: ../shared/data); tests that need them skip without it.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(scr_test_common STATIC common/test_support.cpp)
target_include_directories(scr_test_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scr_test_common PUBLIC scr::data GTest::gtest)

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(data)
add_subdirectory(augment)
add_subdirectory(solver)
add_subdirectory(eval)
add_subdirectory(architecture)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(net)    # torch-free cases always, the rest with LibTorch
add_subdirectory(train)
add_subdirectory(ui)
if(SCR_WITH_TORCH)
  add_subdirectory(cuda)
endif()
if(SCR_BUILD_GUI)
  add_subdirectory(studio)
endif()
