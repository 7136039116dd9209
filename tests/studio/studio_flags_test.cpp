// scr-studio's flags (app/studio/studio_flags.cpp, parsed by the parser `scr` uses): read through
// `scr-studio --print-options` (no window), every flag keeps the default its --help states when absent, reads
// back what it was given, and a number outside its range is a usage error naming the flag. Needs no display.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <map>
#include <regex>
#include <sstream>

#include "common/test_support.h"
#include "core/json_io.h"
#include "solver/solver.h"

namespace scr {
namespace {

std::pair<int, std::string> capture(const std::string& cmd) { return test::run_capture(cmd); }

std::string studio() { return "'" + (test::build_dir() / "bin" / "scr-studio").string() + "'"; }

struct HelpFlag {
  std::string name, value_name, help, default_text;
  bool repeatable = false;
  std::optional<std::pair<long, long>> int_range;
};

// The flags --help lists: "  --name VALUE" then "      help (default: X)".
std::vector<HelpFlag> help_flags() {
  auto [rc, help] = capture(studio() + " --help 2>&1");
  EXPECT_EQ(rc, 0) << help;
  std::vector<HelpFlag> flags;
  std::istringstream in(help);
  std::string line;
  const std::regex head(R"(^  --([a-z0-9-]+)(?: (\S+))?$)"), range(R"(\[an integer in \[(-?\d+), (-?\d+)\]\])"),
      dflt(R"(\(default: (.*)\)$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, head)) {
      flags.push_back({m[1], m[2], "", "", false, std::nullopt});
    } else if (!flags.empty() && line.rfind("      ", 0) == 0) {
      HelpFlag& f = flags.back();
      f.help = line.substr(6);
      f.repeatable = f.help.find("repeatable") != std::string::npos;
      if (std::regex_search(f.help, m, range)) f.int_range = std::make_pair(std::stol(m[1]), std::stol(m[2]));
      if (std::regex_search(f.help, m, dflt)) f.default_text = m[1];
    }
  }
  return flags;
}

Json print_options(const std::string& args, int* rc_out = nullptr, std::string* text_out = nullptr) {
  auto [rc, text] = capture(studio() + " --print-options " + args + " 2>&1");
  if (rc_out) *rc_out = rc;
  if (text_out) *text_out = text;
  if (rc != 0) return Json();
  return Json::parse(text);
}

std::string as_text(const Json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

TEST(studio, every_flag_reads_back_into_its_options) {
  const std::vector<HelpFlag> flags = help_flags();
  ASSERT_GE(flags.size(), 35u);
  const Json absent = print_options("");
  ASSERT_TRUE(absent.is_object());
  // A valid value per kind of flag; `extra` the flags a value needs beside it.
  const std::map<std::string, std::string> samples = {
      {"aug", "scale_min=0.9"}, {"solver", "K=64"},    {"train-set", "batch_size=8"},
      {"oracle", "2,0.3"},      {"size", "640x480"},   {"resolution", "320x240"},
      {"panel", "ransac"},      {"tool", "live"},      {"device", "cpu"},
      {"aug-mode", "3d"},       {"live", "realtime"},  {"frame", "seq-02/frame-000003"},
      {"ui-scale", "1.5"},      {"input", "key=space"}};
  const std::map<std::string, std::string> extra = {
      {"inspect-row", "--evaluate"}, {"export-figures", "--evaluate"}, {"bench", "--scene /x"}};
  int checked = 0;
  for (const HelpFlag& f : flags) {
    if (f.name == "help" || f.name == "print-options") continue;
    SCOPED_TRACE("--" + f.name);
    ASSERT_TRUE(absent.contains(f.name)) << "--print-options lacks " << f.name;
    // Absent: the default --help states (none stated: nothing set).
    if (f.name == "solver") {  // the shared options of the solver's tools: SolverOptions' defaults
      for (const OptionField<SolverOptions>& sf : solver_fields())
        EXPECT_EQ(absent[f.name].at(sf.key), sf.json(SolverOptions{})) << sf.key;
      EXPECT_EQ(absent[f.name].at("seed"), 1);
    } else if (!f.default_text.empty())
      EXPECT_EQ(as_text(absent[f.name]), f.default_text);
    else
      EXPECT_TRUE(absent[f.name].is_null() || absent[f.name] == false || absent[f.name] == Json::array())
          << absent[f.name];
    // Given: read back.
    std::string value;
    if (f.value_name.empty())
      value = "";
    else if (samples.count(f.name))
      value = samples.at(f.name);
    else if (f.int_range)
      value = std::to_string(f.int_range->second);
    else
      value = "/tmp/scr-flag-test-" + f.name;  // a path or a name
    const std::string more = extra.count(f.name) ? " " + extra.at(f.name) : "";
    int rc = 0;
    std::string text;
    const Json given = print_options("--" + f.name + (value.empty() ? "" : " '" + value + "'") + more, &rc, &text);
    ASSERT_EQ(rc, 0) << text;
    const Json& v = given[f.name];
    if (f.value_name.empty()) {
      EXPECT_EQ(v, true);
    } else if (f.name == "solver") {
      EXPECT_EQ(v.at("hypotheses"), 64) << v;
    } else if (f.repeatable) {
      EXPECT_EQ(v, Json::array({value})) << v;
    } else if (f.int_range) {
      EXPECT_EQ(as_text(v), value);
    } else {
      EXPECT_EQ(as_text(v), value);
    }
    ++checked;
    // Out of range: a usage error naming the flag.
    if (f.int_range) {
      const std::string too_big = std::to_string(f.int_range->second + 1);
      print_options("--" + f.name + " " + too_big + more, &rc, &text);
      EXPECT_EQ(rc, 2) << text;
      EXPECT_NE(text.find("option --" + f.name), std::string::npos) << text;
      EXPECT_NE(text.find("out of range"), std::string::npos) << text;
    }
  }
  EXPECT_GE(checked, 33);
  // The rules between flags are usage errors too.
  for (const char* bad :
       {"--inspect-row 0", "--export-figures /tmp/x", "--bench", "--bench --scene /x --screenshot s.png"}) {
    int rc = 0;
    std::string text;
    print_options(bad, &rc, &text);
    EXPECT_EQ(rc, 2) << bad << ":\n" << text;
  }
  EXPECT_EQ(print_options("--bench --scene /x")["train-force"], true) << "the bench retrains into its folder";
  // -h is --help; an unknown flag is a usage error naming it.
  auto [rc_h, h] = capture(studio() + " -h 2>&1");
  EXPECT_EQ(rc_h, 0) << h;
  auto [rc_u, u] = capture(studio() + " --no-such-flag 2>&1");
  EXPECT_EQ(rc_u, 2) << u;
  EXPECT_NE(u.find("--no-such-flag"), std::string::npos) << u;
}

}  // namespace
}  // namespace scr
