# scr-studio needs engine/train (LibTorch): without it only `scr` is built.
if(NOT SCR_WITH_TORCH)
  return()
endif()
add_executable(scr-studio main.cpp studio_app.cpp studio_tools.cpp bench.cpp)
target_link_libraries(scr-studio PRIVATE scr::ui scr_warnings)
set_target_properties(scr-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
