// The training options' flags, shared by `scr train` and `scr bench scenes` (built with LibTorch only): --preset,
// --config, --no-augment, --input and one flag per field of train_option_fields(), and what they resolve to.
#pragma once

#include "args.h"
#include "train/train_options.h"

namespace scr::cli {

// Declares --preset, --config, --no-augment, --input, then a section with a flag per training option.
void add_train_options(Args& args);
// The preset, the config over it, then the flags over both; checked (a bad combination is scr::Error).
TrainOptions train_options_from(const Args& args);

}  // namespace scr::cli
