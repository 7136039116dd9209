// scr-studio as a desktop app. Under Xvfb, driven by --input (input posted through the callbacks GLFW calls,
// and the picker's and plots' own actions): folders dropped on the window open a scene or a model, or the
// folder picker; the picker lists, marks, navigates and opens; the shortcuts browse, play, open and save a
// screenshot; the UI scale follows --ui-scale and the X server's Xft.dpi; a plot saves its pixels and its
// series, reads out the nearest point and zooms. Plus their plain-data parts without a window.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/test_support.h"
#include "core/json_io.h"
#include "data/image_io.h"
#include "data/scene.h"
#include "net/model.h"
#include "panels/folder_picker.h"  // the marks' colours
#include "studio_test_util.h"
#include "vis/folder_listing.h"
#include "vis/plot_view.h"
#include "vis/recent_scenes.h"
#include "vis/tile_grid.h"

namespace scr {
namespace {

using namespace studio_test;  // run_studio, best_match, count_color, small_room, ...

void touch(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "{}";
}

// A folder of folders as the picker sees them: scenes by their split files or scr_scene.json, a model by
// model.json, plain ones, a hidden one and a file.
void make_library(const fs::path& root) {
  touch(root / "Scene7" / "TrainSplit.txt");
  touch(root / "b-test" / "TestSplit.txt");
  touch(root / "synth" / "scr_scene.json");
  touch(root / "model" / "model.json");
  fs::create_directories(root / "plain" / "inner");
  fs::create_directories(root / ".hidden");
  touch(root / "notes.txt");
}

// A small untrained model folder (what the Studio loads; its predictions do not matter here).
fs::path make_model(const fs::path& dir) {
  ModelConfig c;
  c.width = 0.25;
  c.input_width = 64;
  c.input_height = 48;
  Model::create(c, "cpu", 1).save(dir);
  return dir;
}

struct StudioRun {
  int rc = -1;
  cv::Mat image;
  Json state;
  std::string log;
};

// scr-studio in screenshot mode with `args` (each --input step is one argument, quoted here).
StudioRun studio(const test::TempDir& tmp, const std::string& name, const std::string& args,
                 const std::vector<std::string>& steps = {}) {
  const fs::path png = tmp.path() / (name + ".png"), json = tmp.path() / (name + ".json"),
                 log = tmp.path() / (name + ".log");
  std::string all = args + " --size 1280x800 --output-dir " + (tmp.path() / "out").string() + " --screenshot " +
                    png.string() + " --state-json " + json.string();
  for (const std::string& s : steps) all += " --input '" + s + "'";
  StudioRun r;
  r.rc = run_studio(all, tmp.path(), log);
  r.log = read_file_text(log);
  if (fs::exists(png)) r.image = read_color_image(png);
  if (fs::exists(json)) r.state = load_json_file(json);
  return r;
}

std::vector<fs::path> files_in(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

const cv::Vec3b kSceneMark(ui::kSceneMarkRgb[0], ui::kSceneMarkRgb[1], ui::kSceneMarkRgb[2]);
const cv::Vec3b kModelMark(ui::kModelMarkRgb[0], ui::kModelMarkRgb[1], ui::kModelMarkRgb[2]);

}  // namespace

// The plain-data parts.

TEST(studio, images_grid_fits_every_tile_whole_and_as_large_as_it_can) {
  ui::TileGridSpace space;
  space.aspect = 0.75f;
  space.extra_height = 90;
  space.spacing_x = 8;
  space.spacing_y = 4;
  space.max_tile_width = 640;
  const auto fits = [&](const ui::TileGrid& g) {
    const int rows = (space.tiles + g.columns - 1) / g.columns;
    return g.columns * g.tile_width + (g.columns - 1) * space.spacing_x <= space.width + 0.5f &&
           rows * (g.tile_height + space.extra_height) + (rows - 1) * space.spacing_y <= space.height + 0.5f;
  };
  // The tool layouts' Images panel at 1600x1000 (wide and short): one row of five.
  space.width = 700, space.height = 280;
  ui::TileGrid g = ui::fit_tile_grid(space);
  EXPECT_TRUE(fits(g)) << g.columns << " " << g.tile_width;
  EXPECT_EQ(g.columns, 5);
  // Taller than wide: fewer columns, larger tiles, still all whole.
  space.width = 500, space.height = 1400;
  g = ui::fit_tile_grid(space);
  EXPECT_TRUE(fits(g));
  EXPECT_LT(g.columns, 5);
  EXPECT_GT(g.tile_width, (500 - 4 * 8) / 5.0f);
  // Every other column count fits smaller tiles, or does not fit.
  for (int c = 1; c <= 5; ++c) {
    const int rows = (5 + c - 1) / c;
    const float w = std::min((500 - 8.0f * (c - 1)) / c, ((1400 - 4.0f * (rows - 1)) / rows - 90) / 0.75f);
    EXPECT_LE(std::floor(w), g.tile_width + 0.5f) << c;
  }
  // Room to spare: never larger than the image.
  space.width = 5000, space.height = 3000;
  EXPECT_EQ(ui::fit_tile_grid(space).tile_width, 640);
}

TEST(studio, folder_listing_marks_scenes_and_models) {
  test::TempDir tmp;
  make_library(tmp.path());
  const ui::FolderListing l = ui::list_folder(tmp.path() / "." / "");
  ASSERT_TRUE(l.error.empty()) << l.error;
  EXPECT_EQ(l.dir, ui::normal_folder_path(tmp.path()));
  std::vector<std::string> names, kinds;
  for (const ui::FolderEntry& e : l.folders) {
    names.push_back(e.name);
    kinds.push_back(ui::folder_kind_name(e.kind));
  }
  EXPECT_EQ(names, (std::vector<std::string>{"b-test", "model", "plain", "Scene7", "synth"}));  // case-insensitive
  EXPECT_EQ(kinds, (std::vector<std::string>{"scene", "model", "folder", "scene", "scene"}));
  EXPECT_EQ(l.files, 1);
  EXPECT_EQ(l.hidden, 1);
  EXPECT_EQ(ui::list_folder(tmp.path(), true).folders.size(), 6u);  // with .hidden
  const ui::FolderListing missing = ui::list_folder(tmp.path() / "nope");
  EXPECT_TRUE(missing.folders.empty());
  EXPECT_NE(missing.error.find((tmp.path() / "nope").string()), std::string::npos) << missing.error;
  EXPECT_EQ(ui::parent_folder("/"), fs::path("/"));
  EXPECT_EQ(ui::parent_folder(tmp.path() / "plain" / "inner"), ui::normal_folder_path(tmp.path() / "plain"));
  // A dropped file stands for its folder.
  const ui::DroppedPath m = ui::resolve_dropped_path(tmp.path() / "model" / "model.json");
  EXPECT_TRUE(m.exists);
  EXPECT_EQ(m.kind, ui::FolderKind::kModel);
  EXPECT_EQ(m.folder, ui::normal_folder_path(tmp.path() / "model"));
  EXPECT_EQ(ui::resolve_dropped_path(tmp.path() / "Scene7").kind, ui::FolderKind::kScene);
  EXPECT_EQ(ui::resolve_dropped_path(tmp.path() / "plain").kind, ui::FolderKind::kPlain);
  EXPECT_FALSE(ui::resolve_dropped_path(tmp.path() / "nope").exists);
}

TEST(studio, picker_actions_navigate_select_and_choose) {
  test::TempDir tmp;
  make_library(tmp.path());
  using K = ui::PickerAction::Kind;
  ui::FolderPickerState st;
  ui::open_folder_picker(st, ui::FolderKind::kScene, tmp.path() / "plain" / "inner" / "missing");
  EXPECT_TRUE(st.open);
  EXPECT_EQ(st.listing.dir, ui::normal_folder_path(tmp.path() / "plain" / "inner"));  // the nearest that exists
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kUp, ""}));
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kUp, ""}));
  EXPECT_EQ(st.listing.dir, ui::normal_folder_path(tmp.path()));
  EXPECT_EQ(std::string(st.path), st.listing.dir.string());  // the path field follows
  // No such subfolder / folder: an error, the listing stays.
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kEnter, "nope"}));
  EXPECT_NE(st.error.find("no subfolder 'nope'"), std::string::npos) << st.error;
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kGo, (tmp.path() / "nope").string()}));
  EXPECT_NE(st.error.find("no such folder"), std::string::npos) << st.error;
  EXPECT_EQ(st.listing.dir, ui::normal_folder_path(tmp.path()));
  // Open on a model folder in the scene picker: refused, saying what it is.
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kSelect, "model"}));
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kChoose, ""}));
  EXPECT_TRUE(st.open);
  EXPECT_NE(st.error.find("is not a scene folder"), std::string::npos) << st.error;
  EXPECT_NE(st.error.find("it is a model folder"), std::string::npos) << st.error;
  // Open on a plain folder enters it; on the current plain folder it is refused.
  ASSERT_FALSE(ui::apply_picker_action(st, {K::kSelect, "plain"}));
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kChoose, ""}));
  EXPECT_EQ(st.listing.dir, ui::normal_folder_path(tmp.path() / "plain"));
  EXPECT_EQ(st.selected, -1);
  EXPECT_FALSE(ui::apply_picker_action(st, {K::kChoose, ""}));
  EXPECT_TRUE(st.open);
  // A scene: chosen, the picker closes.
  ui::apply_picker_action(st, {K::kUp, ""});
  ui::apply_picker_action(st, {K::kSelect, "Scene7"});
  const auto chosen = ui::apply_picker_action(st, {K::kChoose, ""});
  ASSERT_TRUE(chosen);
  EXPECT_EQ(*chosen, ui::normal_folder_path(tmp.path() / "Scene7"));
  EXPECT_FALSE(st.open);
  // The model picker takes the model folder, also as the current folder.
  ui::open_folder_picker(st, ui::FolderKind::kModel, tmp.path() / "model");
  EXPECT_EQ(ui::apply_picker_action(st, {K::kChoose, ""}), ui::normal_folder_path(tmp.path() / "model"));
  // The text forms (the input script's).
  EXPECT_EQ(ui::parse_picker_action("enter=a b")->arg, "a b");
  EXPECT_EQ(ui::parse_picker_action("up")->kind, K::kUp);
  EXPECT_EQ(ui::parse_picker_action("recent=/x")->kind, K::kChooseRecent);
  for (const char* bad : {"enter=", "enter", "up=1", "sideways", "go="})
    EXPECT_FALSE(ui::parse_picker_action(bad)) << bad;
}

TEST(studio, plot_zoom_pan_nearest_point_and_csv) {
  const ui::XRange full{0, 100};
  // Zoom keeps the point under the mouse where it is: at 80 (4/5 across), half the width -> [40, 90].
  ui::XRange z = ui::zoom_x_range(full, full, 80, 0.5);
  EXPECT_DOUBLE_EQ(z.lo, 40);
  EXPECT_DOUBLE_EQ(z.hi, 90);
  z = ui::zoom_x_range(z, full, 50, 0.5);  // 50 is at 1/5 of [40, 90]: [45, 70]
  EXPECT_DOUBLE_EQ(z.lo, 45);
  EXPECT_DOUBLE_EQ(z.hi, 70);
  EXPECT_EQ(ui::zoom_x_range(z, full, 50, 100), full);  // out: never past the data
  const ui::XRange tiny = ui::zoom_x_range(full, full, 10, 1e-12);
  EXPECT_NEAR(tiny.width(), 1e-4, 1e-12);  // at least 1e-6 of the width
  // Pan stops at the ends, keeping the width.
  EXPECT_EQ(ui::pan_x_range({45, 70}, full, 50), (ui::XRange{75, 100}));
  EXPECT_EQ(ui::pan_x_range({45, 70}, full, -100), (ui::XRange{0, 25}));

  ui::PlotSeries a{"a", {0, 1, 2, 3}, {10, NAN, 30, 40}}, b{"b, c", {0.5, 2.5}, {100, 200}};
  ASSERT_TRUE(ui::data_x_range({a, b}));
  EXPECT_EQ(*ui::data_x_range({a, b}), (ui::XRange{0, 3}));
  EXPECT_FALSE(ui::data_x_range({ui::PlotSeries{"n", {1}, {NAN}}}));
  // Nearest on screen (here x and y in pixels as they are), only what is shown, never a missing y.
  auto same = [](double x, double y) { return std::make_pair(x, y); };
  auto n = ui::nearest_sample({a, b}, {0, 3}, 1.0, 12.0, same);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->series, 0u);
  EXPECT_EQ(n->index, 0u);  // (1, NaN) is not a point; (0, 10) is nearest
  n = ui::nearest_sample({a, b}, {1.5, 3}, 0.0, 150.0, same);
  ASSERT_TRUE(n);
  EXPECT_EQ(n->series, 1u);
  EXPECT_EQ(n->index, 1u);
  EXPECT_DOUBLE_EQ(n->y, 200);
  EXPECT_FALSE(ui::nearest_sample({a}, {10, 20}, 0, 0, same));
  // CSV: every sample, a missing y empty, a label with a comma quoted, full precision.
  ui::PlotSeries p{"p", {1}, {0.1}};
  EXPECT_EQ(ui::plot_csv({a, b, p}, "step"),
            "series,step,value\na,0,10\na,1,\na,2,30\na,3,40\n\"b, c\",0.5,100\n\"b, c\",2.5,200\n"
            "p,1,0.10000000000000001\n");
  EXPECT_EQ(ui::plot_file_stem("validation: within 5 cm / 5 deg"), "validation-within-5-cm-5-deg");
  EXPECT_EQ(ui::plot_file_stem("::"), "plot");
}

TEST(studio, input_steps_and_ui_scale_are_checked_on_the_command_line) {
  const std::string bin = "'" + (test::build_dir() / "bin" / "scr-studio").string() + "' --print-options ";
  for (const char* bad : {"--input key=f1", "--input frobnicate", "--input 'hover=x@2,0'", "--input picker=scene",
                          "--input wheel=x", "--ui-scale 0.1", "--ui-scale big"}) {
    auto [rc, text] = test::run_capture(bin + bad + " 2>&1");
    EXPECT_EQ(rc, 2) << bad << ": " << text;
    EXPECT_NE(text.find(std::string(bad).find("input") != std::string::npos ? "--input" : "--ui-scale"),
              std::string::npos)
        << text;
  }
  auto [rc, text] = test::run_capture(bin + "--input drop=/x --input 'picker:enter=a b' --ui-scale auto 2>&1");
  ASSERT_EQ(rc, 0) << text;
  const Json j = Json::parse(text);
  EXPECT_EQ(j["input"], Json::array({"drop=/x", "picker:enter=a b"}));
  EXPECT_EQ(j["ui-scale"], "auto");
}

// Under Xvfb.

TEST(studio, the_window_opens_at_the_work_area_and_scenes_read_at_resolution) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = small_room();
  Scene s = Scene::open(dir);
  const cv::Mat native = s.load(s.frames(Split::kTrain)[0]).color;
  // No --size: the monitor's work area, here Xvfb's whole 1920x1080 screen (no window manager, no panels).
  const fs::path png = tmp.path() / "work.png", json = tmp.path() / "work.json";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --panel images --screenshot " + png.string() + " --state-json " +
                           json.string(),
                       tmp.path(), tmp.path() / "work.log"),
            0)
      << read_file_text(tmp.path() / "work.log");
  const cv::Mat image = read_color_image(png);
  EXPECT_EQ(image.cols, 1920);
  EXPECT_EQ(image.rows, 1080);
  EXPECT_EQ(load_json_file(json)["frame_size"], std::to_string(native.cols) + "x" + std::to_string(native.rows));
  // --resolution as scr's: the frames are read at that size.
  StudioRun r = studio(tmp, "resolution", "--scene " + dir.string() + " --panel images --resolution 64x48");
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_EQ(r.state["frame_size"], "64x48");
  EXPECT_EQ(r.image.cols, 1280);  // --size given (by studio()): that size
  auto [rc, text] = test::run_capture("'" + (test::build_dir() / "bin" / "scr-studio").string() +
                                      "' --print-options --resolution 64 2>&1");
  EXPECT_EQ(rc, 2) << text;
  EXPECT_NE(text.find("--resolution: '64' is not WxH"), std::string::npos) << text;
}

TEST(studio, dropped_folders_open_a_scene_a_model_or_the_picker) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = small_room(), model = make_model(tmp.path() / "models" / "tiny");
  // A scene folder, then a model's model.json (a file stands for its folder): both open, both are remembered.
  StudioRun r =
      studio(tmp, "drop", "--panel images", {"drop=" + dir.string(), "drop=" + (model / "model.json").string()});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_EQ(r.state["scene"], ui::normal_folder_path(dir).string());
  EXPECT_EQ(r.state["model"], ui::normal_folder_path(model).string());
  Scene s = Scene::open(dir);
  EXPECT_EQ(r.state["frame"], s.frames(Split::kTrain)[0].name());
  EXPECT_LT(best_match(r.image, s.load(s.frames(Split::kTrain)[0]).color), 0.01) << "the dropped scene is not shown";
  const ui::RecentItems recent = ui::load_recent_items(tmp.path() / "config" / "scr" / "recent.json");
  ASSERT_FALSE(recent.scenes.empty());
  ASSERT_FALSE(recent.models.empty());
  EXPECT_EQ(recent.scenes[0], ui::normal_folder_path(dir).string());
  EXPECT_EQ(recent.models[0], ui::normal_folder_path(model).string());
  EXPECT_EQ(count_color(r.image, kSceneMark, 0), 0) << "no picker was asked for";

  // Nothing there: a message. Another folder: the picker opens there, its scenes and models marked.
  const fs::path library = tmp.path() / "library";
  make_library(library);
  r = studio(tmp, "drop2", "", {"drop=" + (tmp.path() / "nope").string()});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_NE(r.state["notice"].get<std::string>().find("no such file or folder"), std::string::npos) << r.state;
  EXPECT_FALSE(r.state["picker"]["open"].get<bool>());
  r = studio(tmp, "drop3", "", {"drop=" + library.string()});
  ASSERT_EQ(r.rc, 0) << r.log;
  const Json& p = r.state["picker"];
  EXPECT_TRUE(p["open"].get<bool>());
  EXPECT_EQ(p["purpose"], "scene");
  EXPECT_EQ(p["dir"], ui::normal_folder_path(library).string());
  ASSERT_EQ(p["entries"].size(), 5u);
  EXPECT_EQ(p["entries"][1], (Json{{"name", "model"}, {"kind", "model"}}));
  EXPECT_EQ(p["entries"][3], (Json{{"name", "Scene7"}, {"kind", "scene"}}));
  // On screen: the marks in their colours (three scenes, one model).
  EXPECT_GT(count_color(r.image, kSceneMark, 0), 30);
  EXPECT_GT(count_color(r.image, kModelMark, 0), 10);
}

TEST(studio, picker_navigates_and_opens_a_scene_and_a_model) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path room = test::copy_small_scene(tmp), model = make_model(tmp.path() / "tiny-model");
  fs::create_directories(tmp.path() / "plain" / "inner");
  // Start deep, go up twice, try the plain folder (Open enters it), come back, pick the scene.
  StudioRun r = studio(
      tmp, "pick", "--panel images",
      {"picker=scene:" + (tmp.path() / "plain" / "inner").string(), "picker:up", "picker:up", "picker:select=plain",
       "picker:choose", "picker:up", "picker:select=" + room.filename().string(), "picker:choose"});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_EQ(r.state["scene"], ui::normal_folder_path(room).string());
  EXPECT_FALSE(r.state["picker"]["open"].get<bool>());
  EXPECT_EQ(r.state["recent"]["scenes"][0], ui::normal_folder_path(room).string());
  Scene s = Scene::open(room);
  EXPECT_LT(best_match(r.image, s.load(s.frames(Split::kTrain)[0]).color), 0.01);
  // The model picker: a scene folder is refused (the picker stays open with the reason), the model is taken.
  r = studio(tmp, "pick-model", "--scene " + room.string() + " --panel images",
             {"picker=model:" + tmp.path().string(), "picker:select=" + room.filename().string(), "picker:choose"});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_TRUE(r.state["picker"]["open"].get<bool>());
  EXPECT_NE(r.state["picker"]["error"].get<std::string>().find("is not a model folder"), std::string::npos);
  EXPECT_EQ(r.state["model"], "");
  r = studio(tmp, "pick-model2", "--scene " + room.string() + " --panel images",
             {"picker=model:" + tmp.path().string(), "picker:enter=tiny-model", "picker:choose"});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_EQ(r.state["model"], ui::normal_folder_path(model).string());
  EXPECT_EQ(r.state["recent"]["models"][0], ui::normal_folder_path(model).string());
  // The recent model, picked from the list in a new run.
  r = studio(tmp, "pick-recent", "--scene " + room.string() + " --panel images",
             {"picker=model:/", "picker:recent=" + ui::normal_folder_path(model).string()});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_EQ(r.state["model"], ui::normal_folder_path(model).string());
  // A picker step without a picker is an error of the script: exit 4.
  r = studio(tmp, "no-picker", "", {"picker:up"});
  EXPECT_EQ(r.rc, 4) << r.log;
  EXPECT_NE(r.log.find("the folder picker is not open"), std::string::npos) << r.log;
}

TEST(studio, shortcuts_browse_open_and_save_a_screenshot) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = small_room();
  Scene s = Scene::open(dir);
  const std::vector<FrameId> train = s.frames(Split::kTrain);
  // Right, right, left: the second frame; Ctrl+S saves the window showing it; Ctrl+O opens the picker.
  StudioRun r = studio(tmp, "keys", "--scene " + dir.string() + " --panel images",
                       {"key=right", "key=right", "key=left", "key=ctrl+s", "key=ctrl+o"});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_EQ(r.state["frame"], train[1].name());
  EXPECT_FALSE(r.state["playing"].get<bool>());
  const std::vector<fs::path> shots = files_in(tmp.path() / "out", ".png");
  ASSERT_EQ(shots.size(), 1u);
  EXPECT_EQ(r.state["saved"], Json::array({shots[0].string()}));
  EXPECT_NE(r.state["notice"].get<std::string>().find(shots[0].string()), std::string::npos);
  const cv::Mat saved = read_color_image(shots[0]);
  EXPECT_EQ(saved.cols, 1280);
  EXPECT_EQ(saved.rows, 800);
  EXPECT_LT(best_match(saved, s.load(train[1]).color), 0.01) << "the screenshot does not show the second frame";
  EXPECT_GT(best_match(saved, s.load(train[0]).color), 0.01);
  EXPECT_TRUE(r.state["picker"]["open"].get<bool>());
  EXPECT_EQ(r.state["picker"]["dir"], ui::parent_folder(dir).string());
  // Space plays.
  r = studio(tmp, "play", "--scene " + dir.string() + " --panel images", {"key=space"});
  ASSERT_EQ(r.rc, 0) << r.log;
  EXPECT_TRUE(r.state["playing"].get<bool>());
}

TEST(studio, ui_scale_sets_the_font_and_sizes) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  // The menu bar's height in the picture: rows of its colour (ImGui's dark MenuBarBg) at the right edge, below
  // the window's border line.
  auto menu_rows = [](const cv::Mat& img) {
    int rows = 0;
    for (int y = 0; y < std::min(img.rows, 80); ++y)
      rows += img.at<cv::Vec3b>(y, img.cols - 3) == cv::Vec3b(36, 36, 36);
    return rows;
  };
  const StudioRun one = studio(tmp, "scale1", "");
  const StudioRun two = studio(tmp, "scale2", "--ui-scale 2");
  ASSERT_EQ(one.rc, 0) << one.log;
  ASSERT_EQ(two.rc, 0) << two.log;
  EXPECT_EQ(one.state["ui"]["scale"].get<double>(), 1.0);  // Xvfb without Xft.dpi: 96 dpi
  EXPECT_EQ(two.state["ui"]["scale"].get<double>(), 2.0);
  EXPECT_EQ(one.state["ui"]["font_px"].get<double>(), 13.0);
  EXPECT_EQ(two.state["ui"]["font_px"].get<double>(), 26.0);
  const double h1 = one.state["ui"]["menu_bar_height"], h2 = two.state["ui"]["menu_bar_height"];
  EXPECT_NEAR(h2, 2 * h1, 2.0);
  EXPECT_NEAR(menu_rows(one.image), h1, 3.0);
  EXPECT_NEAR(menu_rows(two.image), h2, 3.0);
  EXPECT_NEAR(menu_rows(two.image), 2 * menu_rows(one.image), 3.0);
  // The monitor's scale: an X server saying Xft.dpi 192 (as a HiDPI desktop does) gives 2 without the flag
  // (-noreset: else Xvfb forgets the resource when xrdb disconnects).
  if (std::system("command -v xrdb > /dev/null 2>&1") != 0) GTEST_SKIP() << "xrdb not installed";
  const fs::path json = tmp.path() / "dpi.json", log = tmp.path() / "dpi.log";
  const std::string cmd =
      "XDG_CONFIG_HOME=" + (tmp.path() / "config").string() +
      " xvfb-run -a -s '-screen 0 1920x1080x24 -noreset' sh -c \"echo 'Xft.dpi: 192' | xrdb -merge && '" +
      (test::build_dir() / "bin" / "scr-studio").string() + "' --size 1280x800 --screenshot " +
      (tmp.path() / "dpi.png").string() + " --state-json " + json.string() + "\" > " + log.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file_text(log);
  const Json dpi = load_json_file(json);
  EXPECT_EQ(dpi["ui"]["scale"].get<double>(), 2.0);
  EXPECT_EQ(dpi["ui"]["font_px"].get<double>(), 26.0);
}

TEST(studio, plots_save_png_and_csv_read_out_the_nearest_point_and_zoom) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = small_room6();
  const std::string title = "translation error along the sequence";
  const std::string base = "--scene " + dir.string() + " --panel live --oracle 2,0.3 --live fast";
  StudioRun r = studio(tmp, "save", base, {"plot-save=" + title});
  ASSERT_EQ(r.rc, 0) << r.log;
  const Json results = r.state["live"]["results"];
  ASSERT_EQ(results.size(), 6u);
  // The CSV: the series as the live tool holds it (translation in metres, a frame without a pose empty).
  const fs::path csv = tmp.path() / "out" / "translation-error-along-the-sequence.csv";
  ASSERT_TRUE(fs::exists(csv)) << r.log;
  std::istringstream lines(read_file_text(csv));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "series,frame,value");
  for (const Json& res : results) {
    ASSERT_TRUE(std::getline(lines, line));
    char buf[64];
    std::snprintf(buf, sizeof buf, "translation,%d,", res["position"].get<int>());
    std::string expected = buf;
    if (!res["translation_m"].is_null()) {
      std::snprintf(buf, sizeof buf, "%.17g", res["translation_m"].get<double>());
      expected += buf;
    }
    EXPECT_EQ(line, expected);
  }
  EXPECT_FALSE(std::getline(lines, line));
  // The PNG: the plot's own pixels, where the state says the plot is in the window's picture.
  const fs::path png = tmp.path() / "out" / "translation-error-along-the-sequence.png";
  ASSERT_TRUE(fs::exists(png)) << r.log;
  const cv::Mat plot = read_color_image(png);
  Json rec;
  for (const Json& p : r.state["plots"])
    if (p["title"] == title) rec = p;
  ASSERT_FALSE(rec.is_null()) << r.state["plots"];
  EXPECT_NEAR(plot.cols, rec["frame"][2].get<double>(), 1.0);
  EXPECT_NEAR(plot.rows, rec["frame"][3].get<double>(), 1.0);
  EXPECT_TRUE(not_blank(plot));
  cv::Point at;
  EXPECT_LT(best_match(r.image, plot, &at), 0.001);
  EXPECT_NEAR(at.x, rec["frame"][0].get<double>(), 1.0);
  EXPECT_NEAR(at.y, rec["frame"][1].get<double>(), 1.0);
  EXPECT_EQ(r.state["saved"].size(), 2u);

  // Hover over frame 2 (x = 2 of 0..5): the read-out is that sample; the wheel zooms about it.
  const ui::XRange full{rec["full"][0].get<double>(), rec["full"][1].get<double>()};
  ASSERT_EQ(full, (ui::XRange{0, 5}));
  const std::string hover = "hover=" + title + "@0.4,0.5";
  r = studio(tmp, "hover", base, {hover, "wheel=2"});
  ASSERT_EQ(r.rc, 0) << r.log;
  for (const Json& p : r.state["plots"])
    if (p["title"] == title) rec = p;
  ASSERT_FALSE(rec["hover"].is_null()) << rec;
  EXPECT_EQ(rec["hover"]["index"], 2);
  EXPECT_EQ(rec["hover"]["x"].get<double>(), results[2]["position"].get<double>());
  if (!results[2]["translation_m"].is_null()) {
    EXPECT_EQ(rec["hover"]["y"].get<double>(), results[2]["translation_m"].get<double>());
  }
  EXPECT_TRUE(rec["zoomed"].get<bool>());
  const ui::XRange zoomed = ui::zoom_x_range(full, full, 2.0, std::pow(0.8, 2));
  EXPECT_NEAR(rec["shown"][0].get<double>(), zoomed.lo, 0.02);
  EXPECT_NEAR(rec["shown"][1].get<double>(), zoomed.hi, 0.02);
  // A double-click shows everything again.
  r = studio(tmp, "reset", base, {hover, "wheel=2", "double-click"});
  ASSERT_EQ(r.rc, 0) << r.log;
  for (const Json& p : r.state["plots"])
    if (p["title"] == title) rec = p;
  EXPECT_FALSE(rec["zoomed"].get<bool>());
  EXPECT_EQ(rec["shown"][0].get<double>(), 0.0);
  EXPECT_EQ(rec["shown"][1].get<double>(), 5.0);
}

}  // namespace scr
