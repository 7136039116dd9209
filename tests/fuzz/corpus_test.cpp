// The fuzz corpora in every ctest (issue 18): each checked-in seed (tests/fuzz/corpus/<reader>/) and each
// input that fuzzing found (tests/fuzz/crashes/<reader>/) fed to the reader its fuzz target runs
// (fuzz_readers.h): it parses or throws scr::Error, never anything else. Seeds the project wrote ("scr-*")
// parse, the bad ones ("bad-*") are refused; each found input gives the named error of its fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "common/test_support.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/json_io.h"
#include "data/coordinate_cache.h"
#include "data/image_io.h"
#include "fuzz/fuzz_readers.h"
#include "net/model_config.h"
#include "train/checkpoint_set.h"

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
      if (starts_with(name, "bad-")) {
        EXPECT_NE(e, "") << r.name << ": " << f << " must be refused";
      }
      EXPECT_EQ(e.find("internal error"), std::string::npos) << f << ": " << e;
    }
    EXPECT_GT(project_written, 0) << r.name << ": no seed written by the project";
    for (const fs::path& f : files_in(kFuzzDir / "crashes" / r.name)) outcome(r, f);
  }
}

// What fuzzing found (docs/reliability.md#fuzzing), each through the engine function that reads that file.
fs::path found(const std::string& reader, const std::string& file) { return kFuzzDir / "crashes" / reader / file; }

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(fuzz, found_jpeg_huffman_table_of_more_than_256_codes_is_refused_before_stb) {
  // stb_image 2.27 wrote past its Huffman table (UBSan: index 257 out of bounds for stbi_uc[257]).
  const fs::path f = found("image", "jpeg-dht-over-256-codes.jpg");
  const std::string e = test::error_of([&] { read_color_image(f); });
  EXPECT_TRUE(has(e, f.string() + ": corrupt JPEG: a Huffman table (DHT) of ")) << e;
  EXPECT_TRUE(has(e, "codes (at most 256)")) << e;
}

TEST(fuzz, found_jpeg_scan_using_an_undefined_huffman_table_is_refused_before_stb) {
  // A scan naming DC table 3 and AC table 2, which no DHT defines: stb decoded with uninitialised memory
  // (UBSan: index -16706771 out of bounds for stbi_uc[257]).
  const fs::path f = found("image", "jpeg-scan-uses-undefined-huffman-table.jpg");
  const std::string e = test::error_of([&] { read_color_image(f); });
  EXPECT_TRUE(has(e, f.string() + ": corrupt JPEG: a scan uses Huffman table DC 3, which no DHT segment before it "
                                  "defines"))
      << e;
}

TEST(fuzz, found_png_chunk_longer_than_the_file_is_refused_before_stb) {
  // 294 bytes whose IDAT claims 1224737037 bytes: stb allocated 1.2 GB (3 s) before reading it.
  const fs::path f = found("image", "png-idat-claims-1.2gb.png");
  for (auto read : {read_color_image, read_depth_image}) {
    const std::string e = test::error_of([&] { read(f); });
    EXPECT_TRUE(has(e, f.string() + ": truncated PNG: chunk 'IDAT' of 1224737037 bytes runs past the end of the file"))
        << e;
  }
}

TEST(fuzz, found_model_json_int_beyond_int_is_a_named_error) {
  // input_width 640000000000.0: a double cast to int (UBSan: outside the range of representable values).
  const fs::path f = found("model_json", "input-width-6.4e11.json");
  const std::string e = test::error_of([&] { read_model_file(f); });
  EXPECT_TRUE(has(e, f.string() + ": key 'input_width': 640000000000 is out of range")) << e;
  // The same root, made by hand: text keys of another JSON type (nlohmann's type_error before).
  EXPECT_TRUE(has(test::error_of([&] { read_model_file(found("model_json", "by-hand-precision-number.json")); }),
                  "precision: 5 is not text"));
  EXPECT_TRUE(has(test::error_of([&] { read_model_file(found("model_json", "by-hand-init-model-array.json")); }),
                  "init_model: [\"/a\"] is not text"));
}

TEST(fuzz, found_checkpoint_manifest_format_of_another_type_is_a_named_error) {
  const fs::path f = found("train_state", "checkpoint-format-object.json");
  const std::string e = test::error_of([&] { training::CheckpointManifest::from_json(load_json_file(f), f.string()); });
  EXPECT_TRUE(has(e, f.string() + ": format '{}' is not scr-checkpoint-1")) << e;
}

TEST(fuzz, found_metrics_row_with_a_number_beyond_double_is_dropped_on_resume) {
  // 4411e20561088 in a row: nlohmann threw out_of_range (not parse_error), which the resume did not catch.
  test::TempDir tmp;
  const fs::path log = tmp.path() / "metrics.jsonl";
  fs::copy_file(found("metrics", "number-overflow-4411e20561088.jsonl"), log);
  int dropped = -1;
  EXPECT_EQ(test::error_of([&] { dropped = training::drop_metrics_after(log, 100); }), "");
  EXPECT_EQ(dropped, 2);  // that row and the one cut short before it
  EXPECT_EQ(read_file_text(log), "");
}

TEST(fuzz, found_coordinate_cache_entry_of_no_pixels_is_a_miss) {
  // A 0 x 0 entry under its own key: memcpy from the empty vector's null pointer (UBSan).
  const std::vector<uint8_t> bytes = read_file_bytes(found("coord_cache", "entry-of-no-pixels.bin"));
  uint32_t key_len = 0;
  std::memcpy(&key_len, bytes.data() + 8, 4);
  const std::string key(bytes.begin() + 12, bytes.begin() + 12 + key_len);
  EXPECT_FALSE(CoordinateCache::parse(bytes, key));
}

}  // namespace
}  // namespace scr
