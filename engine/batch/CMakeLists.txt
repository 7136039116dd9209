# engine/batch: many scenes as one bench (`scr bench scenes`): the scene set, the plan and output folder, each
# scene task's status, the collect step that builds the paper's Table 1 from the tasks' outputs, and the Slurm
# job-array script, its submission and squeue (scr::batch, torch-free); and one scene's task itself, train then
# evaluate (scene_task.h, scr::batch_task: engine/train and engine/reloc, so LibTorch underneath). The top
# floor of the engine: nothing in it includes batch/.
scr_add_module(batch
  SOURCES collect.cpp process.cpp scene_set.cpp scene_status.cpp scenes_plan.cpp slurm.cpp
  DEPS scr::eval scr::data scr::core)
if(SCR_WITH_TORCH)
  scr_add_module(batch_task
    SOURCES scene_task.cpp
    DEPS scr::batch scr::train scr::reloc scr::net scr::eval scr::data scr::core)
endif()
