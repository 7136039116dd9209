# ui/: Dear ImGui panels and OpenGL views over the engine. Links engine, imgui, glfw, GL; never a torch header.
# Debian's libimgui-dev ships the GLFW and OpenGL3 backends only as example sources: they are compiled here
# from /usr/share/doc/libimgui-dev/examples/backends, never copied into the repository.
add_library(scr_imgui_backends STATIC
  ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
  ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(scr_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(scr_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw OpenGL::GL ${CMAKE_DL_LIBS})

# One folder per target, included as "vis/...", "work/...", "panels/..." (the include root is ui/):
#   ui/vis     scr_ui_vis  pictures and plain data, no OpenGL, no ImGui, no LibTorch
#   ui/work    scr_ui_work the tools' background work (engine/reloc, so LibTorch underneath), no OpenGL
#   ui/panels  scr_ui      Dear ImGui panels and OpenGL views

# ui/vis: the Studio's pictures and plain data without OpenGL (coordinate / depth / error images, the scene's
# point cloud, the orbit camera, line sets, recent scenes and models; the augmentation lab's preview, the
# RANSAC player's trace, the failure inspector's table; the folder picker's listing and state, the plots' zoom
# and CSV, the image tiles' grid): the tests link this to compute what the window must show.
add_library(scr_ui_vis STATIC vis/image_vis.cpp vis/scene_geometry.cpp vis/orbit_camera.cpp vis/line_set.cpp
  vis/recent_scenes.cpp vis/augment_lab.cpp vis/ransac_trace.cpp vis/inspector_table.cpp vis/folder_listing.cpp
  vis/plot_view.cpp vis/tile_grid.cpp)
add_library(scr::ui_vis ALIAS scr_ui_vis)
target_include_directories(scr_ui_vis PUBLIC ${PROJECT_SOURCE_DIR}/ui ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(scr_ui_vis PUBLIC scr::data scr::export scr::augment scr::solver scr::eval PRIVATE scr_warnings)

if(NOT SCR_WITH_TORCH)
  # The Studio drives engine/train and engine/reloc, which need LibTorch.
  message(WARNING "SCR_WITH_TORCH=OFF: ui/ and scr-studio are not built (they need engine/train)")
  return()
endif()
# ui/work: the tools' background work without OpenGL (the browse view's prediction and thumbnails, the RANSAC
# player's runs, the inspector's evaluation, the live localisation worker, the latest-request worker they run
# on): engine/reloc, so LibTorch underneath; the tests link it to drive the workers directly.
add_library(scr_ui_work STATIC work/tool_jobs.cpp work/live_session.cpp work/browse_jobs.cpp)
add_library(scr::ui_work ALIAS scr_ui_work)
target_include_directories(scr_ui_work PUBLIC ${PROJECT_SOURCE_DIR}/ui ${PROJECT_SOURCE_DIR}/engine)
target_link_libraries(scr_ui_work PUBLIC scr::ui_vis scr::reloc scr::data PRIVATE scr_warnings)

# ui/panels: the window, its menus and status bar, the tools' panels, the plots, the 3D view and its renderer.
add_library(scr_ui STATIC
  panels/app_shell.cpp panels/folder_picker.cpp panels/gl_texture.cpp panels/images_panel.cpp panels/layout.cpp
  panels/menu_bar.cpp panels/plot.cpp panels/scene_browser.cpp panels/screenshot.cpp panels/status_bar.cpp
  panels/training_panel.cpp panels/view3d_panel.cpp panels/view3d_renderer.cpp panels/augment_panel.cpp
  panels/ransac_panel.cpp panels/inspector_panel.cpp panels/live_panel.cpp)
add_library(scr::ui ALIAS scr_ui)
target_include_directories(scr_ui PUBLIC ${PROJECT_SOURCE_DIR}/ui ${PROJECT_SOURCE_DIR}/engine)
target_compile_definitions(scr_ui PUBLIC GL_GLEXT_PROTOTYPES)
target_link_libraries(scr_ui PUBLIC scr::ui_vis scr::ui_work scr::train scr::reloc scr::data scr_imgui_backends PRIVATE scr_warnings)
