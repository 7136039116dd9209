// A checkpoint set's JSON files as plain data (engine/train/checkpoint_set.h, torch-free: built without
// LibTorch and in the sanitizer build): train_state.json's reading, moved out of the torch-side resume, and a
// manifest whose format is not text (a fuzz finding, issue 18).
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "core/error.h"
#include "train/checkpoint_set.h"
#include "train/train_options.h"

namespace scr {
namespace {

using test::error_of;
using training::CheckpointManifest;
using training::TrainState;

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string state_error(const std::string& text) {
  return error_of([&] { TrainState::from_json(parse_json_text(text, "ts.json"), "ts.json"); });
}

TEST(train, train_state_reads_its_step_and_checks_the_options_it_was_made_with) {
  const Json options = TrainOptions::preset_options("cpu").to_json();
  const TrainState t = TrainState::from_json({{"step", 30}, {"total_steps", 40}, {"options", options}}, "ts.json");
  EXPECT_EQ(t.step, 30);
  EXPECT_EQ(error_of([&] { t.check_options(options, "ts.json"); }), "");
  Json other = options;
  other["levels"] = 5;
  std::string e = error_of([&] { t.check_options(other, "ts.json"); });
  EXPECT_TRUE(has(e, "ts.json: checkpoint was made with levels = 4, the options say 5")) << e;
  // Options that lack a key are compared as null, not read past (a const operator[] on a missing key).
  e = error_of([&] { t.check_options(Json::object(), "ts.json"); });
  EXPECT_TRUE(has(e, "the options say null")) << e;
  EXPECT_EQ(TrainState::from_json(Json::object(), "ts.json").step, 0);  // no step: 0, as before
}

TEST(train, a_damaged_train_state_is_a_named_error) {
  EXPECT_TRUE(has(state_error("[1]"), "ts.json: not a JSON object"));
  EXPECT_TRUE(has(state_error(R"({"step": -1})"), "step -1 is not a non-negative integer"));
  EXPECT_TRUE(has(state_error(R"({"step": ["fp32"]})"), "is not a non-negative integer"));
  EXPECT_TRUE(has(state_error(R"({"step": 9, "total_steps": 3})"), "step 9 is past its run's 3 steps"));
}

TEST(train, a_manifest_whose_format_is_not_text_is_a_named_error) {
  // Fuzzing found it: json.value("format", "") threw nlohmann's type_error on {}.
  const std::string e = error_of(
      [] { CheckpointManifest::from_json(parse_json_text(R"({"format": {}, "step": 1})", "c.json"), "c.json"); });
  EXPECT_TRUE(has(e, "c.json: format '{}' is not scr-checkpoint-1")) << e;
}

}  // namespace
}  // namespace scr
