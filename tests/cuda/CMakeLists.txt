# Tests that need a CUDA device; each skips with a message where none is usable (every CPU machine, CI).
scr_add_test(test_cuda SOURCES cuda_test.cpp DEPS scr::train scr::net scr_test_common)
