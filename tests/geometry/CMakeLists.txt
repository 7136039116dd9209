scr_add_test(test_geometry SOURCES geometry_test.cpp DEPS scr::geometry)
