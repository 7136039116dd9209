// The options registries drive `scr train`'s flags: every field with a flag reads back (through
// `scr train --print-config`, the options the flags resolve to) into its field, an absent one keeps the
// struct's default, and a value outside its range is a usage error naming the flag.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/test_support.h"
#include "core/json_io.h"
#include "train/train_options.h"

namespace scr {
namespace {

std::pair<int, std::string> capture(const std::string& cmd) { return test::run_capture(cmd); }

std::string scr() { return "'" + (test::build_dir() / "bin" / "scr").string() + "'"; }

// A value of the field other than `current`, inside what it allows.
std::string other_value(const OptionField<TrainOptions>& f, const TrainOptions& current) {
  switch (f.type) {
    case FieldType::kBool:
      return f.get<bool>(current) ? "0" : "1";
    case FieldType::kText: {
      std::string choices = std::string(f.choices) + "|";
      for (size_t a = 0, b; (b = choices.find('|', a)) != std::string::npos; a = b + 1)
        if (choices.substr(a, b - a) != f.get<std::string>(current)) return choices.substr(a, b - a);
      return "";
    }
    case FieldType::kInt:
    case FieldType::kU64: {  // one step from the default (far ends may break rules between fields)
      const double v = std::stod(f.text(current));
      return format_number(v + 1 <= f.hi ? v + 1 : v - 1);
    }
    case FieldType::kDouble: {
      const double v = f.get<double>(current);
      return format_number(v < f.hi ? (v + f.hi) / 2 : (v + f.lo) / 2);
    }
  }
  return "";
}

TEST(cli, every_train_flag_reads_back_into_its_field) {
  const TrainOptions paper = TrainOptions::preset_options("paper");
  auto [rc0, text0] = capture(scr() + " train --print-config --preset paper 2>&1");
  ASSERT_EQ(rc0, 0) << text0;
  const Json absent = Json::parse(text0);
  EXPECT_EQ(absent, paper.to_json()) << "no flag: the struct's defaults (the paper preset is TrainOptions{})";

  // A flag that is valid only beside others (a head phase needs the local network and its length) gets
  // them too; the keys they set may move.
  const std::map<std::string, std::vector<std::pair<std::string, std::string>>> companions = {
      {"buffer_views", {{"architecture", "local"}, {"head_steps", "10"}}},
      {"crop_width", {{"architecture", "local"}, {"crop_height", "8"}}},
      {"crop_height", {{"architecture", "local"}, {"crop_width", "8"}}},
      {"crops_per_view", {{"architecture", "local"}, {"crop_width", "8"}, {"crop_height", "8"}}}};
  // Values where the generic other one (the default + 1) is not allowed beside the companions.
  const std::map<std::string, std::string> values = {{"crop_width", "16"}, {"crop_height", "16"}};
  int flags = 0;
  for (const OptionField<TrainOptions>& f : train_option_fields()) {
    if (!*f.flag) continue;
    ++flags;
    const std::string value = values.count(f.key) ? values.at(f.key) : other_value(f, paper);
    ASSERT_FALSE(value.empty()) << f.key;
    std::string extra;
    std::set<std::string> moved = {f.key};
    if (std::string(f.key) == "epochs") moved.insert("max_steps");
    if (companions.count(f.key)) {
      for (const auto& [key, v] : companions.at(f.key)) {
        const auto* other = find_field(train_option_fields(), key);
        ASSERT_NE(other, nullptr) << key;
        extra += std::string(" --") + other->flag + " " + v;
        moved.insert(key);
      }
    }
    auto [rc, text] =
        capture(scr() + " train --print-config --preset paper --" + f.flag + " " + value + extra + " 2>&1");
    ASSERT_EQ(rc, 0) << "--" << f.flag << " " << value << extra << ":\n" << text;
    const Json j = Json::parse(text);
    TrainOptions expected = paper;
    f.set_text(expected, value, f.key);
    EXPECT_EQ(j.at(f.key), f.json(expected)) << "--" << f.flag << " " << value;
    EXPECT_NE(j.at(f.key), absent.at(f.key)) << "--" << f.flag << " did not change " << f.key;
    for (auto it = j.begin(); it != j.end(); ++it) {  // nothing else moved
      if (!moved.count(it.key())) {
        EXPECT_EQ(*it, absent.at(it.key())) << "--" << f.flag << " changed " << it.key();
      }
    }

    if (f.type == FieldType::kInt || f.type == FieldType::kDouble) {
      const std::string too_big = format_number(f.hi + (f.type == FieldType::kInt ? 1 : f.hi + 1));
      auto [rc_bad, bad] = capture(scr() + " train --print-config --" + f.flag + " " + too_big + " 2>&1");
      EXPECT_EQ(rc_bad, 2) << "--" << f.flag << " " << too_big << ":\n" << bad;
      EXPECT_NE(bad.find("option --" + std::string(f.flag)), std::string::npos) << bad;
      EXPECT_NE(bad.find("out of range"), std::string::npos) << bad;
    }
  }
  EXPECT_GE(flags, 25);
}

// The config file is read through the same registry: a value of the wrong kind is an error naming the key,
// not truncated or converted (issue 18: a width of 640.9 or true was taken).
// A field's member is read only as the type the field holds (the lifted ModelConfig fields included): another
// type is a logic error naming the key, not a read of an int's bytes as a double.
TEST(cli, an_option_field_read_as_another_type_throws_naming_its_key) {
  TrainOptions o = TrainOptions::preset_options("cpu");
  const OptionField<TrainOptions>* batch = find_field(train_option_fields(), "batch_size");
  const OptionField<TrainOptions>* width = find_field(train_option_fields(), "input_width");
  ASSERT_NE(batch, nullptr);
  ASSERT_NE(width, nullptr);
  EXPECT_EQ(batch->get<int>(o), o.batch_size);
  EXPECT_EQ(width->get<int>(o), o.model.input_width);
  for (const OptionField<TrainOptions>* f : {batch, width}) {
    try {
      f->get<double>(o);
      ADD_FAILURE() << f->key << " read as a double";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find(f->key), std::string::npos) << e.what();
    }
  }
}

TEST(cli, config_values_of_the_wrong_kind_are_errors_naming_the_key) {
  test::TempDir dir;
  for (const std::string& bad : {std::string(R"({"input_width": 640.9})"), std::string(R"({"input_width": true})"),
                                 std::string(R"({"input_width": 1e20})"), std::string(R"({"batch_norm": 1})"),
                                 std::string(R"({"schedule": "linear"})"), std::string(R"({"lr": 0.1})"),
                                 std::string(R"({"augmentation": {"scale_min": "big"}})")}) {
    const fs::path config = dir.path() / "c.json";
    std::FILE* f = std::fopen(config.c_str(), "w");
    ASSERT_TRUE(f);
    std::fputs(bad.c_str(), f);
    std::fclose(f);
    auto [rc, text] = capture(scr() + " train --print-config --config '" + config.string() + "' 2>&1");
    EXPECT_NE(rc, 0) << bad << ":\n" << text;
    const Json j = Json::parse(bad);
    const std::string key = j.begin().key() == "augmentation" ? "scale_min" : j.begin().key();
    EXPECT_NE(text.find(key), std::string::npos) << bad << ":\n" << text;
    EXPECT_NE(text.find(config.string()), std::string::npos) << bad << ":\n" << text;
    EXPECT_EQ(text.find("internal error"), std::string::npos) << bad << ":\n" << text;
  }
}

// A bad config changes nothing (all or nothing), and seeds at the edge of 64 bits are errors, not wrap-arounds.
TEST(cli, a_bad_config_changes_nothing_and_seeds_do_not_wrap) {
  TrainOptions o = TrainOptions::preset_options("cpu");
  const Json before = o.to_json();
  EXPECT_THROW(o.merge_json(Json{{"batch_size", 8}, {"width", "wide"}}, "c.json"), Error);
  EXPECT_EQ(o.to_json(), before);
  EXPECT_THROW(o.merge_json(Json::parse(R"({"seed": 18446744073709551616})"), "c.json"), Error);
  const OptionField<TrainOptions>* seed = find_field(train_option_fields(), "seed");
  ASSERT_TRUE(seed);
  EXPECT_THROW(seed->set_text(o, " -1", "--seed"), Error);
  EXPECT_THROW(seed->set_text(o, "99999999999999999999999", "--seed"), Error);
  seed->set_text(o, "12345678901234567", "--seed");
  EXPECT_EQ(o.seed, 12345678901234567ull);
  EXPECT_THROW(o.merge_json(Json{{"seed", -1}}, "c.json"), Error);
  EXPECT_THROW(o.merge_json(Json{{"seed", 2.5}}, "c.json"), Error);
}

}  // namespace
}  // namespace scr
