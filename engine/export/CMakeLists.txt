# engine/export: files for other tools - point clouds as binary PLY (MeshLab, Open3D), camera poses as TUM
# trajectories and COLMAP text models - and the point sets they hold (the scene's cloud, a frame's points).
# Torch-free and GUI-free: `scr export`, `scr eval` / `localize` and the Studio's 3D view all call it.
scr_add_module(export
  SOURCES point_cloud.cpp ply.cpp pose_files.cpp
  DEPS scr::core scr::geometry scr::data scr_opencv Eigen3::Eigen)
