# engine/eval: pose and scene-coordinate metrics, summaries, histograms, report files, the oracle check, and
# the one per-frame pipeline (frame_pipeline.h) that every caller runs a frame with, and the table over many
# scenes (scenes_table.h).
scr_add_module(eval
  SOURCES coordinate_metrics.cpp frame_pipeline.cpp oracle.cpp plots.cpp pose_metrics.cpp report.cpp scenes_table.cpp
  DEPS scr::core scr::geometry scr::data scr::export scr::solver scr_opencv Eigen3::Eigen)
