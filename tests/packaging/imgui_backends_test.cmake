# cmake -DMODULES=<repo>/cmake -DWORK=<scratch> -P imgui_backends_test.cmake: cmake/ScrImguiBackends.cmake finds
# what a backend folder lacks, and its configure error names the folder, the missing files and each fix.
list(APPEND CMAKE_MODULE_PATH "${MODULES}")
include(ScrImguiBackends)
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/empty" "${WORK}/half" "${WORK}/full")
file(WRITE "${WORK}/half/imgui_impl_glfw.cpp" "")
file(WRITE "${WORK}/full/imgui_impl_glfw.cpp" "")
file(WRITE "${WORK}/full/imgui_impl_opengl3.cpp" "")
scr_imgui_backends_missing("${WORK}/empty" m)
if(NOT m STREQUAL "imgui_impl_glfw.cpp;imgui_impl_opengl3.cpp")
  message(FATAL_ERROR "empty folder: missing '${m}'")
endif()
scr_imgui_backends_missing("${WORK}/half" m)
if(NOT m STREQUAL "imgui_impl_opengl3.cpp")
  message(FATAL_ERROR "folder with the GLFW backend only: missing '${m}'")
endif()
scr_imgui_backends_missing("${WORK}/full" m)
if(m)
  message(FATAL_ERROR "complete folder: missing '${m}'")
endif()
scr_require_imgui_backends("${WORK}/full")  # returns quietly

# The configure error, in a child process (FATAL_ERROR ends the script that raises it).
file(WRITE "${WORK}/require.cmake"
     "list(APPEND CMAKE_MODULE_PATH \"${MODULES}\")\ninclude(ScrImguiBackends)\nscr_require_imgui_backends(\"${WORK}/half\")\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -P "${WORK}/require.cmake" RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(rc EQUAL 0)
  message(FATAL_ERROR "scr_require_imgui_backends passed a folder without imgui_impl_opengl3.cpp")
endif()
string(REGEX REPLACE "[ \t\r\n]+" " " flat "${out}")
foreach(expected "${WORK}/half" "imgui_impl_opengl3.cpp" "scripts/install-deps.sh" "--reinstall"
                 "--path-include=/usr/share/doc/libimgui-dev/*" "-DIMGUI_BACKEND_DIR=" "-DSCR_BUILD_GUI=OFF")
  string(FIND "${flat}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the configure error does not say '${expected}':\n${out}")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK}")
message(STATUS "ScrImguiBackends: missing files found, the error names the folder and every fix")
