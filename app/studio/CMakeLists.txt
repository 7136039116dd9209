add_executable(scr-studio main.cpp)
target_link_libraries(scr-studio PRIVATE scr::ui scr_warnings)
set_target_properties(scr-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
