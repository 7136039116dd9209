// Every `scr` command listed in the top-level usage answers --help with exit status 0, and no option is
// declared twice (two declarations of one name would silently shadow each other).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

#include "common/test_support.h"

namespace scr {
namespace {

// Runs `cmd`, returns (exit status, stdout + stderr).
std::pair<int, std::string> capture(const std::string& cmd) {
  std::string out;
  FILE* pipe = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, ""};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(cli, every_command_has_a_help_without_duplicate_options) {
  const fs::path scr = test::build_dir() / "bin" / "scr";
  ASSERT_TRUE(fs::exists(scr)) << scr;
  auto [usage_rc, usage] = capture(scr.string());
  EXPECT_NE(usage_rc, 0) << "scr without a command should fail with its usage";
  // The command list: lines "  name [sub]   description" after "commands:".
  std::vector<std::string> commands;
  std::istringstream in(usage.substr(usage.find("commands:")));
  std::string line;
  std::regex row(R"(^  ([a-z]+(?: [a-z]+)?)\s{2,}\S.*$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, row)) commands.push_back(m[1]);
  }
  ASSERT_GE(commands.size(), 8u) << usage;
  for (const std::string& c : commands) {
    auto [rc, help] = capture(scr.string() + " " + c + " --help");
    EXPECT_EQ(rc, 0) << c << ":\n" << help;
    EXPECT_NE(help.find("usage: scr " + c), std::string::npos) << help;
    std::set<std::string> seen;
    std::istringstream h(help);
    std::regex opt(R"(^  --([a-z0-9-]+)(?: .*)?$)");
    while (std::getline(h, line)) {
      std::smatch m;
      if (!std::regex_match(line, m, opt)) continue;
      EXPECT_TRUE(seen.insert(m[1]).second) << "scr " << c << ": --" << m[1] << " listed twice";
    }
    EXPECT_TRUE(seen.count("help")) << c;
  }
}

}  // namespace
}  // namespace scr
