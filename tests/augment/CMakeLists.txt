# engine/augment: options and sampler, the 2D warp, the 3D re-projection (synthetic and real frames), and
# scr augment (skipped when the scr binary is not built).
scr_add_test(test_augment
  SOURCES test_augment_options.cpp test_augment_2d.cpp test_augment_3d.cpp test_augment_cli.cpp
          test_augment_labels.cpp
  DEPS scr::augment scr::data scr_test_common Threads::Threads)
