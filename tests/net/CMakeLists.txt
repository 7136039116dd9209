scr_add_test(test_net SOURCES net_test.cpp DEPS scr::net scr_test_common ${TORCH_LIBRARIES})
