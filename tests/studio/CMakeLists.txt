# GUI tests: run the real scr-studio under Xvfb (Mesa llvmpipe) in screenshot mode and check the pictures; and
# the Studio's plain-data parts (ui/ without OpenGL) directly. Needs LibTorch like scr-studio itself.
if(NOT SCR_WITH_TORCH)
  return()
endif()
scr_add_test(test_studio SOURCES studio_test.cpp studio_tools_test.cpp studio_flags_test.cpp studio_desktop_test.cpp
  studio_export_test.cpp
  DEPS scr::ui_vis scr::ui_work scr::net scr::reloc scr::train scr::data scr::export scr_test_common scr_opencv)
add_dependencies(test_studio scr)  # studio_export_test runs `scr export cloud`
add_dependencies(test_studio scr-studio)
