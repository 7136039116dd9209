# engine/eval: pose and scene-coordinate metrics, summaries, histograms, report files, the oracle check.
scr_add_module(eval
  SOURCES coordinate_metrics.cpp oracle.cpp plots.cpp pose_metrics.cpp report.cpp
  DEPS scr::core scr::geometry scr::data scr::solver scr_opencv Eigen3::Eigen)
