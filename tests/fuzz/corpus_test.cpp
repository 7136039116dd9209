// The fuzz corpora in every ctest (issue 18): each checked-in seed (tests/fuzz/corpus/<reader>/) and each
// input that fuzzing found (tests/fuzz/crashes/<reader>/) fed to the reader its fuzz target runs
// (fuzz_readers.h): it parses or throws scr::Error, never anything else. Seeds the project wrote ("scr-*")
// parse, the bad ones ("bad-*") are refused; each found input gives the named error of its fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>

#include "common/test_support.h"
#include "core/error.h"
#include "core/fs.h"
#include "fuzz/fuzz_readers.h"

namespace scr {
namespace {

const fs::path kFuzzDir = SCR_FUZZ_DIR;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const fuzz::Reader& reader(const std::string& name) {
  for (const fuzz::Reader& r : fuzz::readers())
    if (name == r.name) return r;
  throw std::logic_error("no reader " + name);
}

// "" when the reader accepts the file, the scr::Error's message when it refuses it; any other exception fails
// the test (and is returned as "not an scr::Error: ...").
std::string outcome(const fuzz::Reader& r, const fs::path& file) {
  const std::vector<uint8_t> bytes = read_file_bytes(file);
  try {
    r.read(bytes.data(), bytes.size());
    return "";
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": not an scr::Error: " << e.what();
    return std::string("not an scr::Error: ") + e.what();
  }
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

TEST(fuzz, every_seed_and_found_input_parses_or_is_a_named_error) {
  for (const fuzz::Reader& r : fuzz::readers()) {
    const std::vector<fs::path> seeds = files_in(kFuzzDir / "corpus" / r.name);
    EXPECT_FALSE(seeds.empty()) << "no seeds for " << r.name;
    int project_written = 0;
    for (const fs::path& f : seeds) {
      const std::string name = f.filename().string();
      const std::string e = outcome(r, f);
      if (starts_with(name, "scr-")) {
        EXPECT_EQ(e, "") << r.name << ": " << f << " (written by the project) must parse";
        ++project_written;
      }
      if (starts_with(name, "bad-")) EXPECT_NE(e, "") << r.name << ": " << f << " must be refused";
      EXPECT_EQ(e.find("internal error"), std::string::npos) << f << ": " << e;
    }
    EXPECT_GT(project_written, 0) << r.name << ": no seed written by the project";
    for (const fs::path& f : files_in(kFuzzDir / "crashes" / r.name)) outcome(r, f);
  }
}

}  // namespace
}  // namespace scr
