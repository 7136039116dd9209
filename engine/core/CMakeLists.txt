scr_add_module(core
  SOURCES cpu_features.cpp fs.cpp job.cpp json_io.cpp log.cpp memory.cpp progress.cpp text.cpp
  DEPS nlohmann_json::nlohmann_json Threads::Threads)
