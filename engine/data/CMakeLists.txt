scr_add_module(data
  SOURCES compact_coords.cpp consistency.cpp coordinate_cache.cpp frame.cpp frame_store.cpp image_io.cpp npy.cpp pose_list.cpp registration.cpp scene.cpp
          scene_config.cpp scene_layout.cpp seven_scenes_files.cpp synth.cpp text_lines.cpp tum_files.cpp
          twelve_scenes_files.cpp
  DEPS scr::core scr::geometry scr_opencv
  PRIVATE_DEPS scr_stb PNG::PNG ZLIB::ZLIB)
