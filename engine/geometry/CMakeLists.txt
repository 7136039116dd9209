scr_add_module(geometry
  SOURCES camera.cpp pose_error.cpp rigid.cpp
  DEPS Eigen3::Eigen)
