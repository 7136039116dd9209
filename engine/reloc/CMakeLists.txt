# engine/reloc: network + solver on images and on a scene's test split. Torch-free (uses scr::Model).
scr_add_module(reloc
  SOURCES evaluation_files.cpp relocalizer.cpp
  DEPS scr::net scr::solver scr::eval scr::export scr::augment scr::data)
