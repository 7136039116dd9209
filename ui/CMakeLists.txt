# ui/: Dear ImGui panels and OpenGL views over the engine. Links engine, imgui, glfw, GL; never a torch header.
# Debian's libimgui-dev ships the GLFW and OpenGL3 backends only as example sources: they are compiled here
# from /usr/share/doc/libimgui-dev/examples/backends, never copied into the repository.
add_library(scr_imgui_backends STATIC
  ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
  ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(scr_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(scr_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw OpenGL::GL ${CMAKE_DL_LIBS})

add_library(scr_ui STATIC app_shell.cpp gl_texture.cpp screenshot.cpp status_bar.cpp scene_panel.cpp)
add_library(scr::ui ALIAS scr_ui)
target_include_directories(scr_ui PUBLIC ${PROJECT_SOURCE_DIR}/ui ${PROJECT_SOURCE_DIR}/engine)
target_compile_definitions(scr_ui PUBLIC GL_GLEXT_PROTOTYPES)
target_link_libraries(scr_ui PUBLIC scr::data scr_imgui_backends PRIVATE scr_warnings)
