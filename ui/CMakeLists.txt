# ui/: Dear ImGui panels and OpenGL views over the engine. Links engine, imgui, glfw, GL; never a torch header.
# Debian's libimgui-dev ships the GLFW and OpenGL3 backends only as example sources: they are compiled here
# from /usr/share/doc/libimgui-dev/examples/backends, never copied into the repository.
add_library(scr_imgui_backends STATIC
  ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
  ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(scr_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(scr_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw OpenGL::GL ${CMAKE_DL_LIBS})

# The Studio's pictures and plain data without OpenGL (coordinate / depth / error images, the scene's point
# cloud, the orbit camera, line sets, recent scenes): the tests link this to compute what the window must show.
add_library(scr_ui_vis STATIC image_vis.cpp scene_geometry.cpp orbit_camera.cpp line_set.cpp recent_scenes.cpp)
add_library(scr::ui_vis ALIAS scr_ui_vis)
target_include_directories(scr_ui_vis PUBLIC ${PROJECT_SOURCE_DIR}/ui ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(scr_ui_vis PUBLIC scr::data PRIVATE scr_warnings)

if(NOT SCR_WITH_TORCH)
  # The Studio drives engine/train and engine/reloc, which need LibTorch.
  message(WARNING "SCR_WITH_TORCH=OFF: ui/ and scr-studio are not built (they need engine/train)")
  return()
endif()
add_library(scr_ui STATIC
  app_shell.cpp browse_jobs.cpp gl_texture.cpp images_panel.cpp layout.cpp plot.cpp scene_browser.cpp screenshot.cpp
  status_bar.cpp training_panel.cpp view3d_panel.cpp view3d_renderer.cpp)
add_library(scr::ui ALIAS scr_ui)
target_include_directories(scr_ui PUBLIC ${PROJECT_SOURCE_DIR}/ui ${PROJECT_SOURCE_DIR}/engine)
target_compile_definitions(scr_ui PUBLIC GL_GLEXT_PROTOTYPES)
target_link_libraries(scr_ui PUBLIC scr::ui_vis scr::train scr::reloc scr::data scr_imgui_backends PRIVATE scr_warnings)
