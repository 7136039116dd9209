# engine/train: batching, the training loop, checkpoints, TrainingSession. training_parts.h (the run's parts)
# and the .cpp files include torch; the public headers (train_options.h, training_session.h, checkpoint_set.h)
# do not.
scr_add_module(train
  SOURCES checkpoint_set.cpp train_options.cpp trainer.cpp training_parts.cpp
  DEPS scr::net scr::reloc scr::augment scr::data scr::core
  PRIVATE_DEPS ${TORCH_LIBRARIES} ZLIB::ZLIB)
