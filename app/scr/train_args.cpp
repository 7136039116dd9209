#include "train_args.h"

namespace scr::cli {

void add_train_options(Args& args) {
  args.option("preset", "NAME",
              "paper (the paper's schedule: width 1, 640x480, batch 16, 800 epochs), cpu (15 minutes of the local "
              "network on the machine it runs on) or cpu-table1 (the previous cpu preset: Table 1's network at "
              "64x48, 12000 steps); see docs/training.md",
              "cpu")
      .option("config", "FILE",
              "training config JSON applied over the preset (keys as in the saved model.json 'train')")
      .flag("no-augment", "train without augmentation (the paper's 'noaug' ablation)")
      .option("input", "WxH", "network input resolution (both of --input-width and --input-height)");
  args.section("training options (each a key of the config and of model.json's 'train'; over the preset and --config)");
  add_field_flags(args, train_option_fields());
}

TrainOptions train_options_from(const Args& args, const std::optional<TrainOptions>& resumed) {
  TrainOptions o = resumed ? *resumed : TrainOptions::preset_options(args.get("preset"));
  if (!args.get("config").empty()) o.merge_json(load_json_file(args.get("config")), args.get("config"));
  if (args.has("no-augment")) o.augment = false;
  if (args.has("steps") && args.has("epochs")) throw UsageError("--steps and --epochs: give one of them");
  apply_field_flags(args, train_option_fields(), o);
  if (args.has("epochs")) o.max_steps = 0;  // the run length in epochs
  // A run length in steps or epochs turns the preset's (or the config's) time budget off, unless --minutes
  // is given too (it then only sets the first steps' provisional length).
  if ((args.has("steps") || args.has("epochs")) && !args.has("minutes")) o.minutes = 0;
  if (args.has("input")) std::tie(o.model.input_width, o.model.input_height) = args.get_size("input");
  o.check();
  return o;
}

}  // namespace scr::cli
