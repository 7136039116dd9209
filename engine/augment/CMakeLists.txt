# engine/augment: the paper's 2D and 3D data augmentation and their parameter sampler (issue 4).
scr_add_module(augment
  SOURCES augment.cpp augment_2d.cpp augment_3d.cpp augment_params.cpp
  DEPS scr::data scr::geometry scr::core scr_opencv)
