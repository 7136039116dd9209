// scr-studio II under Xvfb: the augmentation lab's preview grid is the engine's augmentation of the frame and
// changes with the sliders (and its Save file is a training config); the RANSAC player marks the engine's sampled
// points, inliers and outliers; the failure inspector's first row is the worst frame of the engine's own
// evaluation and opens it; live localisation plays a test sequence with the engine's results. Plus the tools'
// plain-data parts (settings, sorting, trace marks, the live worker) without a window.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <thread>

#include "augment/augment.h"
#include "common/test_support.h"
#include "core/json_io.h"
#include "core/rng.h"
#include "data/image_io.h"
#include "data/scene.h"
#include "eval/oracle.h"
#include "eval/plots.h"
#include "reloc/relocalizer.h"
#include "studio_test_util.h"
#include "train/train_options.h"
#include "train/training_session.h"
#include "vis/augment_lab.h"
#include "vis/image_vis.h"
#include "vis/inspector_table.h"
#include "vis/ransac_trace.h"
#include "vis/scene_geometry.h"
#include "work/live_session.h"
#include "work/tool_jobs.h"

namespace scr {
namespace {

using studio_test::best_match;
using studio_test::count_color;
using studio_test::have_xvfb;
using studio_test::mean_abs_diff;
using studio_test::run_studio;

fs::path scene() { return test::small_synthetic_scene("room", 160, 120, 4, 2); }
fs::path scene6() { return test::small_synthetic_scene("room", 160, 120, 4, 6); }

cv::Rect rect_of(const Json& r) {
  return cv::Rect(static_cast<int>(std::lround(r[0].get<double>())), static_cast<int>(std::lround(r[1].get<double>())),
                  static_cast<int>(std::lround(r[2].get<double>())), static_cast<int>(std::lround(r[3].get<double>())));
}

double json_or_inf(const Json& j) { return j.is_null() ? std::numeric_limits<double>::infinity() : j.get<double>(); }

// One screenshot run: the picture and the --state-json record.
struct Shot {
  cv::Mat image;
  Json state;
  std::string log;
};

Shot shoot(const test::TempDir& tmp, const std::string& name, const std::string& args) {
  const fs::path png = tmp.path() / (name + ".png"), json = tmp.path() / (name + ".json"),
                 log = tmp.path() / (name + ".log");
  const int rc = run_studio(args + " --size 1280x800 --screenshot " + png.string() + " --state-json " + json.string(),
                            tmp.path(), log);
  Shot s;
  s.log = read_file_text(log);
  EXPECT_EQ(rc, 0) << s.log;
  if (rc != 0 || !fs::exists(png) || !fs::exists(json)) return s;
  s.image = read_color_image(png);
  s.state = load_json_file(json);
  return s;
}

// The badness of the inspector, computed here from the engine's evaluation: failures first, then the largest of
// rotation / 5 deg and translation / 5 cm.
double expected_badness(const FrameEvaluation& e) {
  if (!e.success) return std::numeric_limits<double>::infinity();
  return std::max(e.rotation_deg / 5.0, e.translation_m / 0.05);
}

std::vector<std::string> worst_first_names(std::vector<FrameEvaluation> evals) {
  std::stable_sort(evals.begin(), evals.end(), [](const FrameEvaluation& a, const FrameEvaluation& b) {
    const double ba = expected_badness(a), bb = expected_badness(b);
    return ba != bb ? ba > bb : a.frame < b.frame;
  });
  std::vector<std::string> names;
  for (const FrameEvaluation& e : evals) names.push_back(e.frame);
  return names;
}

}  // namespace

TEST(studio, augment_lab_preview_is_the_engines_and_follows_the_sliders) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = scene(), config = tmp.path() / "saved" / "aug.json";
  Scene s = Scene::open(dir);
  const Frame f = s.load(s.frames(Split::kTrain)[0]);  // the frame the Studio browses first
  const ui::SceneGeometry g = ui::build_scene_geometry(dir, SceneOptions{}, ui::GeometryOptions{});
  ASSERT_TRUE(g.error.empty()) << g.error;
  const std::string base = "--scene " + dir.string() + " --panel augment --aug-count 4 --aug-mode 2d ";
  // Zoomed out (scale 0.6-0.65, with the mask overlay), then zoomed in (1.8-2.0): same seeds, other ranges.
  const Shot small =
      shoot(tmp, "small",
            base + "--aug scale_min=0.6 --aug scale_max=0.65 --aug-mask --aug-use --aug-save " + config.string());
  const Shot large = shoot(tmp, "large", base + "--aug scale_min=1.8 --aug scale_max=2.0");
  ASSERT_FALSE(small.image.empty());
  ASSERT_FALSE(large.image.empty());
  // The lab starts from the training panel's options (the cpu preset's); the flags change the scale only.
  AugmentOptions o_small = TrainOptions::preset_options("cpu").augmentation, o_large = o_small;
  o_small.scale_min = 0.6;
  o_small.scale_max = 0.65;
  o_large.scale_min = 1.8;
  o_large.scale_max = 2.0;
  const Json& ss = small.state["augment"]["samples"];
  const Json& sl = large.state["augment"]["samples"];
  ASSERT_EQ(ss.size(), 4u);
  ASSERT_EQ(sl.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE("sample " + std::to_string(k));
    const AugmentResult es =
        augment_with_params(f, ui::preview_options(o_small, ui::PreviewMode::k2d), ui::preview_sample_seed(1, k));
    const AugmentResult el =
        augment_with_params(f, ui::preview_options(o_large, ui::PreviewMode::k2d), ui::preview_sample_seed(1, k));
    ASSERT_DOUBLE_EQ(ss[k]["scale"].get<double>(), 1.0);  // drawn 1:1, so the tile is the image itself
    EXPECT_EQ(ss[k]["mode"], "2d");
    EXPECT_NEAR(ss[k]["params"]["affine"]["scale"].get<double>(), es.params.affine.scale, 1e-12);
    EXPECT_NEAR(sl[k]["params"]["affine"]["scale"].get<double>(), el.params.affine.scale, 1e-12);
    const cv::Mat tile_s = small.image(rect_of(ss[k]["color_rect"]));
    const cv::Mat tile_l = large.image(rect_of(sl[k]["color_rect"]));
    // The tiles are the engine's samples: colour (the small run with the mask overlay), coordinates.
    EXPECT_LT(mean_abs_diff(tile_s, ui::mask_overlay(es.frame.color, es.frame.mask)), 0.5);
    EXPECT_GT(mean_abs_diff(tile_s, es.frame.color), 2.0) << "no mask overlay on the zoomed-out sample";
    EXPECT_LT(mean_abs_diff(tile_l, el.frame.color), 0.5);
    EXPECT_LT(mean_abs_diff(small.image(rect_of(ss[k]["coords_rect"])), ui::coords_to_rgb(es.frame.coords, g.bounds)),
              0.5);
    EXPECT_LT(mean_abs_diff(large.image(rect_of(sl[k]["coords_rect"])), ui::coords_to_rgb(el.frame.coords, g.bounds)),
              0.5);
    // The grid changed with the sliders, and a tile is not the other setting's sample.
    EXPECT_GT(mean_abs_diff(tile_s, tile_l), 10.0);
    EXPECT_GT(mean_abs_diff(tile_l, es.frame.color), 10.0);
  }
  // "Use for training" and "Save": the training options and a config `scr train --config` reads (merge_json).
  EXPECT_DOUBLE_EQ(small.state["augment"]["training_augmentation"]["scale_min"].get<double>(), 0.6);
  EXPECT_TRUE(small.state["augment"]["training_augment"].get<bool>());
  EXPECT_DOUBLE_EQ(large.state["augment"]["training_augmentation"]["scale_min"].get<double>(),
                   TrainOptions::preset_options("cpu").augmentation.scale_min);  // untouched: the preset's
  ASSERT_TRUE(fs::exists(config));
  TrainOptions t = TrainOptions::preset_options("cpu");
  t.augment = false;
  t.merge_json(load_json_file(config), config.string());
  EXPECT_TRUE(t.augment);
  EXPECT_EQ(t.augmentation.to_json(), o_small.to_json());

  // The lab starts from the training tab's ranges, --train-config's included; --aug applies over them.
  const fs::path train_config = tmp.path() / "train.json";
  save_json_file(train_config, Json{{"augmentation", {{"rotation_max_deg", 3.0}, {"translation_max_m", 0.45}}}});
  const Shot configured =
      shoot(tmp, "configured", base + "--train-config " + train_config.string() + " --aug translation_max_m=0.5");
  const Json& lab = configured.state["augment"]["options"];
  EXPECT_DOUBLE_EQ(lab["rotation_max_deg"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(lab["translation_max_m"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(lab["subpixel_depth_ratio"].get<double>(),
                   TrainOptions::preset_options("cpu").augmentation.subpixel_depth_ratio);
  EXPECT_NE(lab["subpixel_depth_ratio"].get<double>(), AugmentOptions{}.subpixel_depth_ratio);  // not the paper's

  // The mix (as training draws it; the paper's, since the cpu preset's is 2D alone): each tile labelled with the
  // engine's mode for its seed.
  const fs::path mix_config = tmp.path() / "mix.json";
  save_json_file(mix_config, Json{{"augmentation", {{"p_2d", 0.4}, {"p_3d", 0.5}, {"p_original", 0.1}}}});
  const Shot mix = shoot(
      tmp, "mix", "--scene " + dir.string() + " --panel augment --aug-count 8 --train-config " + mix_config.string());
  ASSERT_EQ(mix.state["augment"]["samples"].size(), 8u);
  AugmentOptions mixed = TrainOptions::preset_options("cpu").augmentation;
  mixed.p_2d = 0.4, mixed.p_3d = 0.5, mixed.p_original = 0.1;
  std::set<std::string> modes;
  for (int k = 0; k < 8; ++k) {
    Rng rng(ui::preview_sample_seed(1, k));
    const std::string mode = to_string(sample_augment_params(mixed, rng).mode);
    EXPECT_EQ(mix.state["augment"]["samples"][k]["mode"], mode) << "sample " << k;
    modes.insert(mode);
  }
  EXPECT_GE(modes.size(), 2u) << "the seeds should give more than one mode";
}

TEST(studio, ransac_player_marks_the_sampled_points_inliers_and_outliers) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = scene();
  Scene s = Scene::open(dir);
  const int index = 1;
  const FrameId id = s.frames(Split::kTest)[index];
  // The engine's run of this frame, as `scr localize --oracle --noise-px 1 --outliers 0.3` does it (K = 64).
  OracleOptions o;
  o.noise_px = 1;
  o.outlier_ratio = 0.3;
  o.solver.ransac.hypotheses = 64;
  const Frame f = s.load(id);
  const PinholeCamera cam = s.full_camera(id);
  SolverOptions so = o.solver;
  so.trace = true;
  const FrameRun run = run_frame(frame_input(f, cam), o.source(), {}, so, o.grid, 1);
  const std::vector<Correspondence>& corr = run.correspondences;
  const SolverResult& r = run.solver;
  ASSERT_TRUE(r.success);
  int k = 0;  // the first valid hypothesis that is not the winner
  while (k < 64 && (!r.trace.hypotheses[k].valid || k == r.trace.winner)) ++k;
  ASSERT_LT(k, 64);
  const HypothesisTrace& h = r.trace.hypotheses[k];

  const Shot shot = shoot(tmp, "ransac",
                          "--scene " + dir.string() + " --panel ransac --oracle 1,0.3 --solver hypotheses=64 --frame " +
                              id.name() + " --ransac-step " + std::to_string(k));
  ASSERT_FALSE(shot.image.empty());
  const Json& st = shot.state["ransac"];
  EXPECT_EQ(st["frame"], id.name());
  EXPECT_EQ(st["kind"], "hypothesis");
  EXPECT_EQ(st["score"].get<int>(), h.score);
  EXPECT_EQ(st["inliers_drawn"].get<int>(), h.score);
  EXPECT_EQ(st["winner"].get<int>(), r.trace.winner);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(st["sample"][j].get<int>(), h.sample[j]);
  // The player's run is the CLI's: its final pose has localize_oracle's errors for this frame.
  const OracleRun cli = localize_oracle(s, o);
  EXPECT_NEAR(json_or_inf(st["final_rotation_deg"]), cli.frames[index].evaluation.rotation_deg, 1e-9);
  EXPECT_NEAR(json_or_inf(st["final_translation_m"]), cli.frames[index].evaluation.translation_m, 1e-9);

  // Where the engine's sampled points are on screen, the overlay has its yellow squares.
  const cv::Rect image = rect_of(st["image_rect"]);
  const double scale = st["scale"].get<double>();
  auto screen = [&](const Eigen::Vector2d& px) {
    return cv::Point(static_cast<int>(std::floor(image.x + (px.x() + 0.5) * scale)),
                     static_cast<int>(std::floor(image.y + (px.y() + 0.5) * scale)));
  };
  const cv::Vec3b yellow(255, 230, 0), green(40, 220, 60), red(235, 45, 45);
  for (int j = 0; j < 4; ++j) {
    const cv::Point c = screen(corr[h.sample[j]].pixel);
    EXPECT_GT(count_color(shot.image, yellow, 0, cv::Rect(c.x - 12, c.y - 12, 25, 25)), 12) << "sample " << j;
  }
  EXPECT_EQ(count_color(shot.image, yellow, 0, cv::Rect(0, 0, image.x, shot.image.rows)), 0);  // only on the image
  // Correspondences the hypothesis clearly counts as inliers are green there, clear outliers red.
  int checked_in = 0, green_in = 0, checked_out = 0, red_out = 0;
  for (size_t i = 0; i < corr.size(); ++i) {
    if (!is_usable(corr[i])) continue;
    bool near_sample = false;
    for (int j = 0; j < 4; ++j) near_sample |= (corr[i].pixel - corr[h.sample[j]].pixel).norm() * scale < 16;
    if (near_sample) continue;
    const Eigen::Vector3d p = h.cam_from_world * corr[i].p_world;
    const double err = p.z() > 0 ? (cam.project(p) - corr[i].pixel).norm() : 1e9;
    const cv::Point c = screen(corr[i].pixel);
    const cv::Vec3b shown = shot.image.at<cv::Vec3b>(c.y, c.x);
    if (err < 0.8 * o.solver.ransac.inlier_threshold_px) {
      ++checked_in;
      green_in += shown == green;
    } else if (err > 1.5 * o.solver.ransac.inlier_threshold_px) {
      ++checked_out;
      red_out += shown == red;
    }
  }
  ASSERT_GT(checked_in, 20);
  ASSERT_GT(checked_out, 20);
  EXPECT_GT(green_in, 0.95 * checked_in);
  EXPECT_GT(red_out, 0.95 * checked_out);
  // The winner: marked in magenta in the score chart (left) and as a frustum in the 3D view (bottom right).
  const cv::Vec3b magenta(255, 0, 255);
  EXPECT_GT(count_color(shot.image, magenta, 0, cv::Rect(0, image.y + image.height, 700, 110)), 20);
  EXPECT_GT(count_color(shot.image, magenta, 0, cv::Rect(720, 330, 550, 430)), 10);
}

TEST(studio, inspector_first_row_is_the_worst_frame_of_the_engines_evaluation) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = scene6(), figures = tmp.path() / "figures";
  Scene s = Scene::open(dir);
  OracleOptions o;
  o.noise_px = 3;
  o.outlier_ratio = 0.6;
  const OracleRun engine = localize_oracle(s, o);
  const std::vector<FrameEvaluation> evals = engine.evaluations();
  const std::vector<std::string> order = worst_first_names(evals);
  ASSERT_EQ(order.size(), 6u);

  const Shot shot = shoot(tmp, "inspector",
                          "--scene " + dir.string() + " --panel inspector --oracle 3,0.6 --evaluate --inspect-row 0 " +
                              "--export-figures " + figures.string());
  ASSERT_FALSE(shot.image.empty());
  const Json& rows = shot.state["inspector"]["rows"];
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0]["frame"], order[0]) << "the first row is not the worst frame";
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i]["frame"], order[i]) << "row " << i;
    auto e = std::find_if(evals.begin(), evals.end(), [&](const FrameEvaluation& x) { return x.frame == order[i]; });
    EXPECT_NEAR(json_or_inf(rows[i]["rotation_deg"]), e->rotation_deg, 1e-9);
    EXPECT_NEAR(json_or_inf(rows[i]["translation_m"]), e->translation_m, 1e-9);
    EXPECT_EQ(rows[i]["inliers"].get<int>(), e->inliers);
  }
  // The row was opened in every panel: the browsed frame, its picture in the image panel.
  EXPECT_EQ(shot.state["frame"], order[0]);
  EXPECT_EQ(shot.state["inspector"]["selected"], order[0]);
  // The tool layout's Images panel draws all five tiles, here smaller than the image (GL's linear filter).
  const float tile_w = shot.state["images_panel"]["tile_width"].get<float>();
  ASSERT_GT(tile_w, 16);
  EXPECT_EQ(shot.state["images_panel"]["tiles_whole"], 5);
  const auto as_tile = [&](const std::string& frame) {
    const cv::Mat color = s.load(FrameId::parse(frame)).color;
    cv::Mat small;
    cv::resize(color, small,
               cv::Size(static_cast<int>(tile_w), static_cast<int>(std::floor(tile_w * color.rows / color.cols))), 0, 0,
               cv::INTER_LINEAR);
    return small;
  };
  const double worst = best_match(shot.image, as_tile(order[0]));
  EXPECT_LT(worst, 0.02);
  for (size_t i = 1; i < order.size(); ++i) EXPECT_GT(best_match(shot.image, as_tile(order[i])), worst) << order[i];
  // The figures are Figure 3 as `scr eval --report` draws it (no Figure 4 without a network).
  const ErrorHistograms h = error_histograms(evals);
  ASSERT_TRUE(fs::exists(figures / "figure3_rotation.png"));
  ASSERT_TRUE(fs::exists(figures / "figure3_translation.png"));
  EXPECT_FALSE(fs::exists(figures / "figure4_coordinate_error.png"));
  EXPECT_EQ(mean_abs_diff(read_color_image(figures / "figure3_rotation.png"),
                          plot_cumulative(h.rotation_deg, "rotation error (deg)", s.name())),
            0.0);
  EXPECT_EQ(mean_abs_diff(read_color_image(figures / "figure3_translation.png"),
                          plot_cumulative(h.translation_m, "translation error (m)", s.name())),
            0.0);
  // ... and drawn in the app: the curves' red (200, 40, 40), resampled, in the inspector's lower part.
  EXPECT_GT(count_color(shot.image, {200, 40, 40}, 40, cv::Rect(0, 450, 700, 330)), 50);
}

// --poses (issue 19) is the scene's ground truth for every tool: a pose file that names all frames but the last
// test frame leaves the inspector's evaluation one row short, and the state names the ground truth.
TEST(studio, poses_flag_is_the_scenes_ground_truth_for_the_tools) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = scene6(), poses = tmp.path() / "poses.txt";
  const Scene s = Scene::open(dir);
  std::vector<PoseEstimate> lines;
  for (Split split : {Split::kTrain, Split::kTest})
    for (const FrameId& id : s.frames(split))
      if (!(split == Split::kTest && id == s.frames(Split::kTest).back()))
        lines.push_back({s.image_name(id), s.load_world_from_cam(id).inverse()});
  write_pose_estimates(poses, lines);
  const Shot shot =
      shoot(tmp, "poses",
            "--scene " + dir.string() + " --poses " + poses.string() + " --panel inspector --oracle 3,0.6 --evaluate");
  ASSERT_FALSE(shot.image.empty());
  EXPECT_EQ(shot.state["ground_truth"]["source"], "pose_files") << shot.state;
  EXPECT_EQ(shot.state["ground_truth"]["files"][0], poses.string());
  EXPECT_EQ(shot.state["ground_truth"]["frames_left_out"], 1);
  EXPECT_EQ(shot.state["inspector"]["rows"].size(), 5u);
}

TEST(studio, live_localisation_plays_the_sequence_with_the_engines_results) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  const fs::path dir = scene6();
  Scene s = Scene::open(dir);
  OracleOptions o;
  o.noise_px = 2;
  o.outlier_ratio = 0.3;
  const OracleRun engine = localize_oracle(s, o);
  const Shot shot = shoot(tmp, "live", "--scene " + dir.string() + " --panel live --oracle 2,0.3 --live fast");
  ASSERT_FALSE(shot.image.empty());
  const Json& live = shot.state["live"];
  EXPECT_EQ(live["done"].get<int>(), 6);
  EXPECT_EQ(live["frames"].get<int>(), 6);
  EXPECT_GT(live["fps"].get<double>(), 0.0);
  ASSERT_EQ(live["results"].size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(live["results"][i]["frame"], engine.frames[i].evaluation.frame);
    EXPECT_NEAR(json_or_inf(live["results"][i]["rotation_deg"]), engine.frames[i].evaluation.rotation_deg, 1e-9);
    EXPECT_NEAR(json_or_inf(live["results"][i]["translation_m"]), engine.frames[i].evaluation.translation_m, 1e-9);
  }
  EXPECT_NE(shot.log.find("live: 6 of 6 frames"), std::string::npos) << shot.log;
  // The 3D view (bottom right): the estimated (yellow) and ground-truth (light green) paths and frustums.
  const cv::Rect view(720, 330, 550, 430);
  EXPECT_GT(count_color(shot.image, {255, 220, 0}, 0, view), 20) << "no estimated trajectory";
  EXPECT_GT(count_color(shot.image, {120, 255, 120}, 0, view), 20) << "no ground-truth trajectory";
}

// The plain-data parts, without a window.

TEST(studio, augment_settings_keep_the_mix_and_name_bad_keys) {
  AugmentOptions o;
  ui::set_augment_option(o, "p_2d=0.6");
  EXPECT_DOUBLE_EQ(o.p_2d, 0.6);
  EXPECT_NEAR(o.p_2d + o.p_3d + o.p_original, 1.0, 1e-12);
  EXPECT_NEAR(o.p_3d / o.p_original, 5.0, 1e-9);  // the other two keep their ratio (0.5 : 0.1)
  ui::set_augment_option(o, "rotation_max_deg=10");
  EXPECT_DOUBLE_EQ(o.rotation_max_deg, 10.0);
  EXPECT_NE(test::error_of([&] { ui::set_augment_option(o, "zoom=2"); }).find("zoom"), std::string::npos);
  EXPECT_NE(test::error_of([&] { ui::set_augment_option(o, "scale_min=30"); }).find("scale_min"), std::string::npos);
  ui::set_augment_option(o, "scale_min=1.8");  // past scale_max: the range's other end follows
  EXPECT_DOUBLE_EQ(o.scale_max, 1.8);
  ui::set_augment_option(o, "scale_max=0.5");
  EXPECT_DOUBLE_EQ(o.scale_min, 0.5);
  EXPECT_FALSE(test::error_of([&] { ui::set_augment_option(o, "scale_min"); }).empty());
  ui::rebalance_mix(o, "p_original");  // nothing moved: still sums to 1
  EXPECT_NEAR(o.p_2d + o.p_3d + o.p_original, 1.0, 1e-12);
  o.p_2d = o.p_3d = 0;
  o.p_original = 0.2;
  ui::rebalance_mix(o, "p_original");
  EXPECT_DOUBLE_EQ(o.p_2d, 0.4);
  EXPECT_DOUBLE_EQ(o.p_3d, 0.4);
  // Every slider's paper value is the engine's default.
  const Json paper = AugmentOptions{}.to_json();
  for (const ui::AugmentSlider& s : ui::augment_sliders()) EXPECT_DOUBLE_EQ(s.paper, paper[s.key].get<double>());
  // The saved config is a training config.
  test::TempDir tmp;
  ui::save_augment_config(tmp.path() / "a.json", o);
  TrainOptions t = TrainOptions::preset_options("paper");
  t.merge_json(load_json_file(tmp.path() / "a.json"), "a.json");
  EXPECT_EQ(t.augmentation.to_json(), o.to_json());
}

TEST(studio, solver_settings_parse_and_check) {
  SolverOptions o;
  uint64_t seed = 1;
  ui::set_solver_option(o, seed, "K=64");
  ui::set_solver_option(o, seed, "tau=5.5");
  ui::set_solver_option(o, seed, "refinement_steps=3");
  ui::set_solver_option(o, seed, "P=40");
  ui::set_solver_option(o, seed, "Q=20");
  ui::set_solver_option(o, seed, "seed=9");
  EXPECT_EQ(o.ransac.hypotheses, 64);
  EXPECT_DOUBLE_EQ(o.ransac.inlier_threshold_px, 5.5);
  EXPECT_EQ(o.refinement_steps, 3);
  EXPECT_EQ(o.refinement_max_inliers, 40);
  EXPECT_EQ(o.refinement_min_inliers, 20);
  EXPECT_EQ(seed, 9u);
  EXPECT_NE(test::error_of([&] { ui::set_solver_option(o, seed, "hypotheses=0"); }).find("hypotheses"),
            std::string::npos);
  ui::set_solver_option(o, seed, "threads=2");  // every field of the registry, as scr's --threads
  EXPECT_EQ(o.ransac.threads, 2);
  const std::string unknown = test::error_of([&] { ui::set_solver_option(o, seed, "nope=2"); });
  EXPECT_NE(unknown.find("nope"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("inlier_threshold_px (tau)"), std::string::npos) << unknown;  // the registry's list
  EXPECT_FALSE(test::error_of([&] { ui::set_solver_option(o, seed, "K=1.5"); }).empty());
  EXPECT_EQ(o.ransac.hypotheses, 64);  // a rejected value changes nothing
}

TEST(studio, worst_first_puts_failures_then_the_furthest_outside_the_box) {
  auto row = [](const std::string& name, bool ok, double rot, double trans) {
    ui::InspectorRow r;
    r.id = FrameId::parse(name);
    r.success = ok;
    r.rotation_deg = ok ? rot : std::numeric_limits<double>::infinity();
    r.translation_m = ok ? trans : std::numeric_limits<double>::infinity();
    return r;
  };
  std::vector<ui::InspectorRow> rows = {row("seq-01/frame-000001", true, 1.0, 0.01),
                                        row("seq-01/frame-000002", true, 20.0, 0.02),  // 4x the rotation limit
                                        row("seq-01/frame-000003", false, 0, 0),
                                        row("seq-01/frame-000004", true, 2.0, 0.30),  // 6x the translation limit
                                        row("seq-01/frame-000000", false, 0, 0)};
  ui::sort_worst_first(rows);
  std::vector<int> numbers;
  for (const auto& r : rows) numbers.push_back(r.id.number);
  EXPECT_EQ(numbers, (std::vector<int>{0, 3, 4, 2, 1}));  // failures (by name), 6x, 4x, then within
  ui::sort_rows(rows, ui::InspectorColumn::kRotation, false);
  EXPECT_EQ(rows.front().id.number, 1);
  EXPECT_FALSE(rows.back().success);  // +inf sorts last ascending
  ui::sort_rows(rows, ui::InspectorColumn::kFrame, true);
  EXPECT_EQ(rows.front().id.number, 4);
  EXPECT_DOUBLE_EQ(ui::badness(row("seq-01/frame-000009", true, 2.5, 0.01)), 0.5);
}

TEST(studio, trace_marks_are_the_solvers_inliers) {
  Scene s = Scene::open(scene());
  const FrameId id = s.frames(Split::kTest)[0];
  CoordinateSource source;
  source.oracle = true;
  source.noise_px = 1;
  source.outlier_ratio = 0.4;
  ui::RansacRun run;
  run.image_camera = s.full_camera(id);
  const Frame f = s.load(id);
  run.world_from_cam_gt = f.world_from_cam;
  SolverOptions so;
  so.ransac.hypotheses = 32;
  so.trace = true;
  ui::take_frame_run(run, run_frame(frame_input(f, run.image_camera), source, {}, so, GridOptions{}, 5), so);
  ASSERT_TRUE(run.result.success);
  const int planted = static_cast<int>(std::count(run.planted.begin(), run.planted.end(), 1));
  EXPECT_NEAR(planted, 0.4 * run.result.usable_correspondences, 1.0);
  auto inliers = [](const std::vector<ui::Mark>& m) {
    return static_cast<int>(std::count(m.begin(), m.end(), ui::Mark::kInlier));
  };
  const SolverTrace& t = run.result.trace;
  ASSERT_EQ(run.hypothesis_marks.size(), 32u);
  for (int k = 0; k < 32; ++k) EXPECT_EQ(inliers(run.hypothesis_marks[k]), t.hypotheses[k].score) << k;
  EXPECT_EQ(inliers(run.final_marks), run.result.inlier_count);
  ASSERT_EQ(run.refinement.size(), t.refinement.size());
  for (size_t r = 0; r < t.refinement.size(); ++r)
    EXPECT_EQ(run.refinement[r].inliers, inliers(run.refinement[r].marks));
  // Almost no planted outlier is an inlier of the final pose.
  int planted_in = 0;
  for (size_t i = 0; i < run.planted.size(); ++i)
    planted_in += run.planted[i] && run.final_marks[i] == ui::Mark::kInlier;
  EXPECT_LT(planted_in, planted / 20 + 1);
  // The timeline: K hypotheses, the refinement steps, the final pose.
  EXPECT_EQ(ui::player_step_count(run), 32 + static_cast<int>(t.refinement.size()) + 1);
  EXPECT_EQ(ui::player_step(run, 31).kind, ui::PlayerStep::Kind::kHypothesis);
  EXPECT_EQ(ui::player_step(run, 1000).kind, ui::PlayerStep::Kind::kFinal);
  if (!t.refinement.empty()) {
    EXPECT_EQ(ui::player_step(run, 32).kind, ui::PlayerStep::Kind::kRefinement);
  }
  EXPECT_LT(run.final_error.translation_m, 0.05);
}

TEST(studio, live_session_gives_the_oracles_results_and_seeks) {
  const fs::path dir = scene6();
  Scene s = Scene::open(dir);
  ui::LiveRequest r;
  r.scene_dir = dir;
  r.source.oracle = true;
  r.source.noise_px = 2;
  r.source.outlier_ratio = 0.3;
  r.sequence = s.frames(Split::kTest)[0].sequence;
  r.start = 2;
  OracleOptions o;
  o.noise_px = 2;
  o.outlier_ratio = 0.3;
  const OracleRun engine = localize_oracle(s, o);
  ui::LiveSession live(r);
  ASSERT_EQ(live.frame_count(), 6);
  live.start();
  std::vector<std::optional<ui::LiveFrame>> results(6);
  std::vector<int> order;
  for (int spin = 0; spin < 3000 && (live.running() || order.size() < 4); ++spin) {
    while (auto f = live.poll()) {
      order.push_back(f->position);
      results[f->position] = std::move(*f);
    }
    if (!live.running() && order.size() >= 4) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  while (auto f = live.poll()) {
    order.push_back(f->position);
    results[f->position] = std::move(*f);
  }
  EXPECT_TRUE(live.finished()) << live.error();
  EXPECT_EQ(order, (std::vector<int>{2, 3, 4, 5}));  // from the start position to the end
  for (int p = 2; p < 6; ++p) {
    ASSERT_TRUE(results[p]);
    EXPECT_EQ(results[p]->evaluation.frame, engine.frames[p].evaluation.frame);
    EXPECT_DOUBLE_EQ(results[p]->evaluation.rotation_deg, engine.frames[p].evaluation.rotation_deg);
    EXPECT_DOUBLE_EQ(results[p]->evaluation.translation_m, engine.frames[p].evaluation.translation_m);
  }
  const ui::LiveStats st = ui::live_stats(results);
  EXPECT_EQ(st.frames, 4);
  EXPECT_GT(st.fps, 0.0);
  EXPECT_GT(st.pipeline_fps, 0.0);
  // Real time: every position from the start is either localised or dropped (late), once, in order.
  ui::LiveRequest rt = r;
  rt.realtime = true;
  rt.capture_hz = 400;  // faster than the pipeline on any machine here: some frames are dropped
  rt.start = 0;
  ui::LiveSession paced(rt);
  paced.start();
  std::vector<int> seen;
  for (int spin = 0; spin < 3000; ++spin) {
    while (auto f = paced.poll()) seen.push_back(f->position);
    if (!paced.running()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  while (auto f = paced.poll()) seen.push_back(f->position);
  EXPECT_TRUE(paced.finished()) << paced.error();
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());  // no frame twice
  EXPECT_EQ(static_cast<int>(seen.size()) + paced.dropped(), 6);
  EXPECT_EQ(seen.back(), 5);  // the last frame is always localised
  // No model and the model source: a message, not a crash.
  ui::LiveRequest bad = r;
  bad.source.oracle = false;
  EXPECT_NE(test::error_of([&] { ui::LiveSession x(bad); }).find("no model"), std::string::npos);
  bad.sequence = "seq-99";
  bad.source.oracle = true;
  EXPECT_NE(test::error_of([&] { ui::LiveSession x(bad); }).find("seq-99"), std::string::npos);
}

// One frame, one pose (issue 17): every caller runs a frame through the engine's run_frame with seeds from
// the frame's name, so the same frame gets the same pose, bit for bit, from scr eval on all test frames, on a
// subset, scr localize on the frame's image file, the RANSAC player, the failure inspector (on a subset) and
// live localisation. (With seeds from a frame's position in the frames run, a subset's frames got other poses.)
// Trains `options` briefly on a tiny room and checks every caller's pose against scr eval's.
void expect_one_pose_from_every_caller(const TrainOptions& options) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene("room", 160, 120, 8, 6, 21);
  // A model with some signal (the solver must find poses for the comparison to mean anything): a short fit.
  TrainRequest req;
  req.scene_dir = dir;
  req.out_dir = tmp.path() / "model";
  req.options = options;
  {
    TrainingSession session(req);
    session.start();
    session.wait();
  }
  auto model = std::make_shared<const Model>(Model::load(req.out_dir, "cpu"));
  Scene scene = Scene::open(dir);
  const std::vector<FrameId>& test = scene.frames(Split::kTest);
  ASSERT_EQ(test.size(), 6u);

  EvaluationOptions all_options;
  const EvaluationRun all = evaluate_model(scene, *model, all_options);
  ASSERT_EQ(all.frames.size(), 6u);
  std::map<std::string, FrameEvaluation> truth;  // the full evaluation's result per frame
  int solved = 0;
  for (const EvaluatedFrame& f : all.frames) {
    truth[f.pose.frame] = f.pose;
    solved += f.pose.success;
  }
  ASSERT_GE(solved, 3) << "the tiny model should give poses";
  auto expect_same = [&](const std::string& caller, const std::string& frame, bool success, const Rigid3& est,
                         int inliers) {
    ASSERT_TRUE(truth.count(frame)) << caller << ": " << frame;
    const FrameEvaluation& t = truth.at(frame);
    EXPECT_EQ(success, t.success) << caller << ": " << frame;
    EXPECT_EQ(inliers, t.inliers) << caller << ": " << frame;
    if (success && t.success) {
      EXPECT_TRUE(est.matrix() == t.world_from_cam_est.matrix()) << caller << ": " << frame;
    }
  };

  // scr eval on a subset (3 of 6, evenly spaced: positions 0, 2, 5).
  EvaluationOptions subset_options;
  subset_options.max_frames = 3;
  const EvaluationRun subset = evaluate_model(scene, *model, subset_options);
  ASSERT_EQ(subset.frames.size(), 3u);
  for (const EvaluatedFrame& f : subset.frames)
    expect_same("eval --frames 3", f.pose.frame, f.pose.success, f.pose.world_from_cam_est, f.pose.inliers);

  // scr localize on the frames' image files (the full-resolution colour, the scene's camera).
  for (const FrameId& id : test) {
    const fs::path image = scene.paths(id).color;
    const LocalizeResult r = localize_image(*model, read_color_image(image), scene.full_camera(id), SolverOptions{},
                                            GridOptions{}, 1, image_key(image));
    expect_same("localize", id.name(), r.solver.success, r.solver.world_from_cam, r.solver.inlier_count);
  }

  // The RANSAC player (trace on) on every test frame.
  ui::RansacScenes scenes;
  for (const FrameId& id : test) {
    ui::RansacRequest rr;
    rr.model = model;
    rr.scene_dir = dir;
    rr.id = id;
    const ui::RansacRun run = ui::run_ransac_request(scenes, rr);
    ASSERT_TRUE(run.error.empty()) << run.error;
    expect_same("player", id.name(), run.result.success, run.result.world_from_cam, run.result.inlier_count);
  }

  // The failure inspector on 3 frames.
  ui::EvaluationRequest er;
  er.model = model;
  er.scene_dir = dir;
  er.max_frames = 3;
  const ui::InspectorRun inspected = ui::run_evaluation(er, [] { return false; });
  ASSERT_TRUE(inspected.error.empty()) << inspected.error;
  ASSERT_EQ(inspected.rows.size(), 3u);
  for (const ui::InspectorRow& row : inspected.rows)
    expect_same("inspector", row.id.name(), row.success, row.world_from_cam_est, row.inliers);

  // Live localisation of the first test sequence.
  ui::LiveRequest lr;
  lr.model = model;
  lr.scene_dir = dir;
  lr.sequence = test[0].sequence;
  ui::LiveSession live(lr);
  live.start();
  int seen = 0;
  for (int spin = 0; spin < 4000 && (live.running() || seen == 0); ++spin) {
    while (auto f = live.poll()) {
      ASSERT_TRUE(f->error.empty()) << f->error;
      expect_same("live", f->id.name(), f->evaluation.success, f->evaluation.world_from_cam_est, f->evaluation.inliers);
      ++seen;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  while (auto f = live.poll()) {
    expect_same("live", f->id.name(), f->evaluation.success, f->evaluation.world_from_cam_est, f->evaluation.inliers);
    ++seen;
  }
  EXPECT_TRUE(live.finished()) << live.error();
  EXPECT_EQ(seen, live.frame_count());
}

TEST(studio, a_frame_gets_one_pose_from_every_caller) {
  TrainOptions o = TrainOptions::preset_options("cpu-table1");
  o.model.width = 0.25;
  o.model.levels = 5;
  o.replicas = 1;
  o.batch_size = 4;
  o.augment = false;
  o.max_steps = 120;
  o.warmup_steps = 10;
  o.validate_every = 0;
  o.validation_frames = 2;
  o.device = "cpu";
  expect_one_pose_from_every_caller(o);
}

// The same for the local network of the cpu preset (its output at stride 8: 20x15 points a frame here).
TEST(studio, a_frame_gets_one_pose_from_every_caller_with_the_local_network) {
  TrainOptions o = TrainOptions::preset_options("cpu");
  o.minutes = 0;
  o.buffer_views = 0;  // phase 1 alone: the head phase changes the weights, not the pipeline
  o.model.width = 0.5;
  o.model.input_width = 160;
  o.model.input_height = 120;
  o.batch_size = 4;
  o.augment = false;
  o.max_steps = 150;
  o.learning_rate = 2e-3;
  o.loss_clamp_m = 0;
  o.warmup_steps = 10;
  o.validate_every = 0;
  o.validation_frames = 2;
  o.precision = "fp32";
  o.device = "cpu";
  expect_one_pose_from_every_caller(o);
}

}  // namespace scr
