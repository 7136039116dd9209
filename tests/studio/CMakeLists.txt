# GUI tests: run the real scr-studio under Xvfb (Mesa llvmpipe) in screenshot mode and check the pictures.
scr_add_test(test_studio SOURCES studio_test.cpp DEPS scr::data scr_test_common scr_opencv)
add_dependencies(test_studio scr-studio)
