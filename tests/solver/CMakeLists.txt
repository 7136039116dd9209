# engine/solver: each layer on its own (p3p, ransac, refine) and the top-level solve_pose.
scr_add_test(solver_tests
  SOURCES p3p_test.cpp refine_test.cpp ransac_test.cpp solver_test.cpp correspondences_test.cpp
  DEPS scr::solver scr_test_common)
