# engine/solver: Algorithm 1 of the paper in three layers (p3p -> ransac + refine -> solve_pose).
scr_add_module(solver
  SOURCES correspondences.cpp p3p.cpp ransac.cpp refine.cpp solver.cpp synthetic.cpp benchmark.cpp
  DEPS scr::core scr::geometry scr_opencv Eigen3::Eigen
  PRIVATE_DEPS scr_opencv_calib3d Threads::Threads)
# The inlier test must give the same answer in the vectorised scoring loop and the scalar checks (the trace
# and the refinement rely on it): no contraction into FMA, whatever -march says.
set_source_files_properties(ransac.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
