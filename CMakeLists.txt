cmake_minimum_required(VERSION 3.18)
project(scr-studio VERSION 0.1.0 LANGUAGES C CXX)

# scr-studio: camera relocalisation by full-frame scene coordinate regression (Li et al., RSS 2018).
# Three floors, one way: engine/ (computation, one library per module) <- ui/ (ImGui panels) <- app/.
option(SCR_BUILD_GUI "Build ui/ and scr-studio (GLFW + Dear ImGui + OpenGL 3.3)" ON)
option(SCR_BUILD_TESTS "Build the GoogleTest suites (ctest)" ON)
option(SCR_WITH_TORCH "Build the LibTorch modules (engine/net, engine/train) and the commands that use them" ON)
option(SCR_BUILD_FUZZ "Build the readers' libFuzzer targets (tests/fuzz; clang, without LibTorch and the GUI; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(SCR_CCACHE ccache)
if(SCR_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${SCR_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SCR_CCACHE})
endif()

# `cmake --install build --prefix P`: P/bin/scr, P/bin/scr-studio (with the GUI), P/share/doc/scr-studio (LICENSE,
# README, docs). The programs read no files of their own at run time, so an installed copy runs from anywhere.
# A library found outside the system's folders (a pip LibTorch) stays on the installed programs' RPATH.
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ScrFuzz)  # first: with SCR_BUILD_FUZZ its flags instrument every target made after it
include(ScrDependencies)
include(ScrModule)

add_subdirectory(engine)
add_subdirectory(app)
if(SCR_BUILD_GUI)
  add_subdirectory(ui)
endif()
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
if(SCR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(SCR_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
