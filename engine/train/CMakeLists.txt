# engine/train: batching, the training loop, checkpoints, TrainingSession, and one scene's task of a scenes
# bench (scene_task.h: train, evaluate, status). training_parts.h (the run's parts) and trainer.cpp /
# training_parts.cpp / checkpoint_set.cpp / train_options.cpp include torch or zlib; the public headers
# (train_options.h, training_session.h, checkpoint_set.h, run_training.h, scene_task.h) include no torch.
scr_add_module(train
  SOURCES checkpoint_set.cpp run_training.cpp scene_task.cpp train_options.cpp trainer.cpp training_parts.cpp
  DEPS scr::net scr::reloc scr::batch scr::augment scr::data scr::core
  PRIVATE_DEPS ${TORCH_LIBRARIES} ZLIB::ZLIB)
