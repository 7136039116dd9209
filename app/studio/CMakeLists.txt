# scr-studio needs engine/train (LibTorch): without it only `scr` is built.
if(NOT SCR_WITH_TORCH)
  return()
endif()
# The app (composition, the browse view, the window and desktop), then one file per tool (tools/, listed in tools/make_tool.cpp).
add_executable(
  scr-studio main.cpp studio_flags.cpp studio_app.cpp browse_view.cpp studio_panels.cpp studio_desktop.cpp input_script.cpp
  bench.cpp
  tools/make_tool.cpp tools/training_tool.cpp tools/augment_tool.cpp tools/ransac_tool.cpp tools/inspector_tool.cpp
  tools/live_tool.cpp)
target_include_directories(scr-studio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scr-studio PRIVATE scr::ui scr_app_args scr_warnings)
set_target_properties(scr-studio PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS scr-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
