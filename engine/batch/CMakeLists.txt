# engine/batch: many scenes as one bench (issue 20): the scene set, the plan and output folder, each scene
# task's status, the collect step that builds the paper's Table 1 from the tasks' outputs, and the Slurm
# job-array script, its submission and squeue. Torch-free (the scene task itself is engine/train's).
scr_add_module(batch
  SOURCES collect.cpp process.cpp scene_set.cpp scene_status.cpp scenes_plan.cpp slurm.cpp
  DEPS scr::eval scr::data scr::core)
