# `scr`: one cmd_*.cpp per group of commands; each registers itself (cli.h), so adding a command is adding a file.
file(GLOB SCR_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
if(NOT SCR_WITH_TORCH)
  # The network commands need engine/net and engine/train.
  list(FILTER SCR_COMMAND_SOURCES EXCLUDE REGEX "cmd_net[^/]*\\.cpp$")
else()
  list(APPEND SCR_COMMAND_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/train_args.cpp)  # scr train's and bench scenes' flags
endif()
add_executable(scr main.cpp cli.cpp ${SCR_COMMAND_SOURCES})
target_include_directories(scr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# scr links every engine module (the list grows as scr_add_module is called).
get_property(SCR_ALL_MODULES GLOBAL PROPERTY SCR_ENGINE_MODULES)
target_link_libraries(scr PRIVATE ${SCR_ALL_MODULES} scr_app_args scr_warnings)
if(SCR_WITH_TORCH)
  target_compile_definitions(scr PRIVATE SCR_HAVE_TORCH)
endif()
set_target_properties(scr PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS scr RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
