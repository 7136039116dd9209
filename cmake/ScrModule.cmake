# scr_add_module(NAME SOURCES ... [DEPS ...] [PRIVATE_DEPS ...])
# One static library per engine module, target scr_<NAME> (alias scr::<NAME>). A module sees only the
# headers of what it links, so its DEPS line is the module's whole dependency list. Engine modules never link
# GLFW, ImGui or OpenGL; only net/ and train/ link Torch (tests/architecture checks both).
function(scr_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(scr_${name} STATIC ${M_SOURCES})
  add_library(scr::${name} ALIAS scr_${name})
  target_include_directories(scr_${name} PUBLIC ${PROJECT_SOURCE_DIR}/engine)
  target_link_libraries(scr_${name} PUBLIC ${M_DEPS} PRIVATE scr_warnings ${M_PRIVATE_DEPS})
  set_target_properties(scr_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set_property(GLOBAL APPEND PROPERTY SCR_ENGINE_MODULES scr::${name})
endfunction()

# scr_add_test(NAME SOURCES ... DEPS ...): one GoogleTest executable; its cases are registered with ctest
# one by one (names module.case).
function(scr_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest GTest::gtest_main scr_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "SCR_BUILD_DIR=${PROJECT_BINARY_DIR}")
endfunction()
