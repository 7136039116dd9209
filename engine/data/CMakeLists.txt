scr_add_module(data
  SOURCES consistency.cpp coordinate_cache.cpp frame.cpp image_io.cpp npy.cpp registration.cpp scene.cpp scene_config.cpp
          seven_scenes_files.cpp synth.cpp
  DEPS scr::core scr::geometry scr_opencv
  PRIVATE_DEPS scr_stb PNG::PNG ZLIB::ZLIB)
