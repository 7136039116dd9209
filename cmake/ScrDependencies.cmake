# Every third-party dependency is found here, once; modules link the imported targets by name.
# All come from Debian bookworm packages (scripts/install-deps.sh); nothing is downloaded at build time.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# OpenCV: its CMake package where it is installed whole (Debian's libopencv-dev). A prefix that holds only the
# modules the engine uses (the GPU run's unpacked Debian packages, scripts/gpu/) has no usable package file
# (OpenCVModules.cmake checks every module's library), so the three libraries are found one by one there.
find_package(OpenCV 4 QUIET COMPONENTS core imgproc calib3d)
if(NOT OpenCV_FOUND)
  find_path(SCR_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  foreach(m core imgproc calib3d)
    find_library(SCR_OPENCV_${m}_LIBRARY opencv_${m})
    if(NOT SCR_OPENCV_INCLUDE_DIR OR NOT SCR_OPENCV_${m}_LIBRARY)
      message(FATAL_ERROR "OpenCV 4 (core, imgproc, calib3d) not found: install libopencv-dev "
                          "(scripts/install-deps.sh) or put a prefix that holds it on CMAKE_PREFIX_PATH")
    endif()
    add_library(opencv_${m} SHARED IMPORTED)
    set_target_properties(opencv_${m} PROPERTIES IMPORTED_LOCATION "${SCR_OPENCV_${m}_LIBRARY}"
                                                 INTERFACE_INCLUDE_DIRECTORIES "${SCR_OPENCV_INCLUDE_DIR}")
  endforeach()
  set(OpenCV_INCLUDE_DIRS "${SCR_OPENCV_INCLUDE_DIR}")
  message(STATUS "OpenCV: ${SCR_OPENCV_core_LIBRARY} (found by file: no usable OpenCV package file)")
endif()
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
# libpng (libpng-dev) writes the PNG files; imgcodecs would too, but Debian's pulls in GDAL (docs/architecture.md).
find_package(PNG REQUIRED)

# stb (libstb-dev) ships its implementations in libstb; the engine reads images with it, not with imgcodecs.
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
add_library(scr_stb INTERFACE)
target_include_directories(scr_stb SYSTEM INTERFACE ${STB_INCLUDE_DIR})
if(SCR_BUILD_FUZZ)
  # The fuzz build compiles stb_image's implementation from the same header, instrumented (tests/fuzz).
  add_library(scr_stb_image STATIC ${PROJECT_SOURCE_DIR}/tests/fuzz/stb_image_impl.c)
  target_include_directories(scr_stb_image SYSTEM PUBLIC ${STB_INCLUDE_DIR})
  target_link_libraries(scr_stb INTERFACE scr_stb_image)
else()
  target_link_libraries(scr_stb INTERFACE ${STB_LIBRARY})
endif()

# OpenCV as one interface target with only the components the engine may use.
add_library(scr_opencv INTERFACE)
target_include_directories(scr_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(scr_opencv INTERFACE opencv_core opencv_imgproc)
add_library(scr_opencv_calib3d INTERFACE)
target_link_libraries(scr_opencv_calib3d INTERFACE scr_opencv opencv_calib3d)

if(SCR_WITH_TORCH)
  # Debian's libtorch-dev (CPU) or a CUDA LibTorch found through CMAKE_PREFIX_PATH
  # (e.g. `python -c 'import torch; print(torch.utils.cmake_prefix_path)'`).
  find_package(Torch REQUIRED)
  message(STATUS "LibTorch ${Torch_VERSION} at ${TORCH_INSTALL_PREFIX}, C++ flags '${TORCH_CXX_FLAGS}'")
  # PyTorch's headers demand C++20 from 2.13 on (#error in ATen/ATen.h); 1.13 (Debian) and 2.11 build as C++17.
  if(Torch_VERSION VERSION_GREATER_EQUAL 2.13 AND CMAKE_CXX_STANDARD LESS 20)
    set(CMAKE_CXX_STANDARD 20)
    set(CMAKE_CXX_SCAN_FOR_MODULES OFF)  # no C++20 modules here; CMake would look for a scanner
    message(STATUS "LibTorch ${Torch_VERSION} needs C++20: building as C++20")
  endif()
  # The libstdc++ ABI flag of this LibTorch must hold for the whole program (std::string crosses modules).
  if(TORCH_CXX_FLAGS)
    string(APPEND CMAKE_CXX_FLAGS " ${TORCH_CXX_FLAGS}")
  endif()
endif()

if(SCR_BUILD_GUI)
  find_package(OpenGL REQUIRED)
  find_package(glfw3 3.3 REQUIRED)
  find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
  find_library(IMGUI_LIBRARY imgui REQUIRED)
  # Debian's libimgui-dev ships the GLFW / OpenGL3 backends as example sources: compile them from there
  # (cmake/ScrImguiBackends.cmake: what is missing on a system whose dpkg leaves /usr/share/doc out, and the fix).
  include(ScrImguiBackends)
  set(IMGUI_BACKEND_DIR "${SCR_IMGUI_BACKEND_DEFAULT_DIR}" CACHE PATH
      "folder with Dear ImGui's imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
  if(IMGUI_BACKEND_DIR MATCHES "NOTFOUND$")  # left in the cache by a failed search of an earlier configure
    set_property(CACHE IMGUI_BACKEND_DIR PROPERTY VALUE "${SCR_IMGUI_BACKEND_DEFAULT_DIR}")
  endif()
  scr_require_imgui_backends("${IMGUI_BACKEND_DIR}")
endif()

# Warnings for the project's own code only.
add_library(scr_warnings INTERFACE)
target_compile_options(scr_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
