# engine/train: batching, the training loop, checkpoints, TrainingSession (one scene's task of a scenes bench,
# which trains and evaluates, is engine/batch's scene_task.h). training_parts.h (the run's parts) and the .cpp
# files of scr::train include torch; the public headers (train_options.h, training_session.h,
# checkpoint_set.h, run_training.h) do not.
# scr::train_config: the torch-free part (TrainOptions, checkpoint sets, train_state.json), built without
# LibTorch too (the tests and tests/fuzz reach it there).
scr_add_module(train_config
  SOURCES checkpoint_set.cpp metrics_log.cpp time_budget.cpp train_options.cpp
  DEPS scr::net_config scr::augment scr::core
  PRIVATE_DEPS ZLIB::ZLIB)
if(SCR_WITH_TORCH)
  scr_add_module(train
    SOURCES head_phase.cpp run_training.cpp trainer.cpp training_parts.cpp
    DEPS scr::train_config scr::net scr::reloc scr::augment scr::data scr::core
    PRIVATE_DEPS ${TORCH_LIBRARIES})
endif()
