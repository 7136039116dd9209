// scr-studio under Xvfb (Mesa llvmpipe): screenshots are not blank and show the engine's own images (template
// matching against the same engine / ui functions), the 3D view shows points and frustums, training curves
// appear, a bad path or a broken frame is a message; plus the GUI's plain-data parts without a window.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "common/test_support.h"
#include "core/json_io.h"
#include "data/image_io.h"
#include "data/scene.h"
#include "eval/plots.h"
#include "net/model.h"
#include "reloc/relocalizer.h"
#include "studio_test_util.h"
#include "train/metrics_log.h"
#include "vis/image_vis.h"
#include "vis/line_set.h"
#include "vis/orbit_camera.h"
#include "vis/recent_scenes.h"
#include "vis/scene_geometry.h"
#include "work/latest_worker.h"

namespace scr {
namespace {

using studio_test::best_match;
using studio_test::count_color;
using studio_test::have_xvfb;
using studio_test::not_blank;
using studio_test::run_studio;

const cv::Vec3b kStatusRed(255, 140, 102);  // ui/panels/status_bar.cpp's message colour (1.0, 0.55, 0.4)

fs::path scene() { return test::small_synthetic_scene("room", 160, 120, 4, 2); }

}  // namespace

TEST(studio, images_panel_shows_the_engines_images) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  fs::path dir = scene(), shot = tmp.path() / "images.png";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --screenshot " + shot.string() + " --panel images --size 1280x800",
                       tmp.path(), tmp.path() / "log.txt"),
            0)
      << read_file_text(tmp.path() / "log.txt");
  cv::Mat img = read_color_image(shot);
  ASSERT_EQ(img.cols, 1280);
  ASSERT_EQ(img.rows, 800);
  EXPECT_TRUE(not_blank(img));
  Scene s = Scene::open(dir);
  Frame f = s.load(s.frames(Split::kTrain)[0]);
  // Colour, pixel for pixel.
  cv::Point at_color, at_gt, at_depth;
  EXPECT_LT(best_match(img, f.color, &at_color), 0.01);
  // Ground-truth coordinates as the Studio draws them: XYZ -> RGB over the scene's box (the point cloud's).
  ui::SceneGeometry g = ui::build_scene_geometry(dir, SceneOptions{}, ui::GeometryOptions{});
  ASSERT_TRUE(g.error.empty()) << g.error;
  cv::Mat gt = ui::coords_to_rgb(f.coords, g.bounds);
  EXPECT_LT(best_match(img, gt, &at_gt), 0.01);
  // Depth, colour-mapped over the frame's range.
  cv::Mat depth = ui::depth_from_coords(f.coords, f.world_from_cam);
  float lo, hi;
  ui::finite_range(depth, lo, hi);
  EXPECT_LT(best_match(img, ui::colorize(depth, lo, hi), &at_depth), 0.01);
  // Side by side, left to right, on one row.
  EXPECT_LT(at_color.x, at_depth.x);
  EXPECT_LT(at_depth.x, at_gt.x);
  EXPECT_EQ(at_color.y, at_gt.y);
  // The checks can fail: another frame's pictures are not there, nor a box other than the scene's.
  Frame other = s.load(s.frames(Split::kTest)[1]);
  EXPECT_GT(best_match(img, other.color), 0.01);
  ui::Bounds3 wrong = g.bounds;
  wrong.max += Eigen::Vector3f::Constant(0.5f);
  EXPECT_GT(best_match(img, ui::coords_to_rgb(f.coords, wrong)), 0.01);
  // The scene went into the recent list.
  std::vector<std::string> recent = ui::load_recent_scenes(tmp.path() / "config" / "scr" / "recent.json");
  ASSERT_FALSE(recent.empty());
  EXPECT_EQ(fs::path(recent[0]), dir);
}

TEST(studio, view3d_shows_points_frustums_and_trajectories) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  fs::path dir = scene(), shot = tmp.path() / "3d.png";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --screenshot " + shot.string() + " --panel 3d --size 1280x800",
                       tmp.path(), tmp.path() / "log.txt"),
            0)
      << read_file_text(tmp.path() / "log.txt");
  cv::Mat img = read_color_image(shot);
  // The 3D image fills the panel below its two rows of controls; its background is RenderSettings::background.
  cv::Rect view(20, 100, img.cols - 40, img.rows - 160);
  const cv::Vec3b background(15, 18, 23);
  const int total = view.area(), bg = count_color(img, background, 1, view);
  EXPECT_GT(bg, total / 10) << "the 3D view's background is missing";
  EXPECT_GT(total - bg, 20000) << "too few non-background pixels: no point cloud?";
  // Lines in their own colours: the current frame's ground-truth frustum, the two splits' trajectories.
  EXPECT_GT(count_color(img, {60, 235, 90}, 0, view), 30) << "no ground-truth frustum";
  EXPECT_GT(count_color(img, {80, 140, 255}, 0, view), 10) << "no training trajectory";
  EXPECT_GT(count_color(img, {255, 170, 60}, 0, view), 5) << "no test trajectory";
  // The current frame's points, tinted (0.2, 0.9, 0.3).
  EXPECT_GT(count_color(img, {51, 230, 77}, 1, view), 200) << "no ground-truth frame points";
  // No estimated pose without a model: no red frustum.
  EXPECT_EQ(count_color(img, {255, 60, 60}, 0, view), 0);
}

TEST(studio, training_curves_appear_and_the_model_predicts) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  fs::path dir = scene(), shot = tmp.path() / "training.png", out = tmp.path() / "model";
  {
    std::ofstream cfg(tmp.path() / "train.json");
    // The cpu preset's local network and its head phase, small: 12 steps, then 6 head steps on a buffer of 6 views.
    cfg << R"({"architecture": "local", "width": 0.25, "input_width": 64, "input_height": 48, "batch_size": 2,
               "replicas": 1, "torch_threads": 1, "max_steps": 12, "buffer_views": 6, "head_steps": 6, "head_batch": 64,
               "warmup_steps": 2, "log_every": 1, "validate_every": 6, "validation_frames": 1,
               "checkpoint_every": 12, "workers": 1, "device": "cpu", "seed": 3})";
  }
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --train --train-config " + (tmp.path() / "train.json").string() +
                           " --train-out " + out.string() + " --screenshot " + shot.string() +
                           " --panel training --frames 5 --size 1280x800 --timeout 240",
                       tmp.path(), tmp.path() / "log.txt"),
            0)
      << read_file_text(tmp.path() / "log.txt");
  cv::Mat img = read_color_image(shot);
  EXPECT_TRUE(not_blank(img));
  // The curves in their colours (ui/panels/training_panel.cpp): loss, learning rate, validation error.
  EXPECT_GT(count_color(img, {90, 180, 255}, 0), 100) << "no loss curve";
  EXPECT_GT(count_color(img, {250, 190, 60}, 0), 100) << "no learning-rate curve";
  EXPECT_GT(count_color(img, {255, 110, 90}, 0), 20) << "no validation-error curve";
  // The run wrote a model folder that the Studio (and scr) can load.
  ASSERT_TRUE(fs::exists(out / "model.json"));
  ASSERT_TRUE(fs::exists(out / "weights.pt"));

  // Opening that model shows the curves its run recorded (metrics.jsonl), with no run of the Studio's own.
  const MetricsLog log = read_metrics_log(out / "metrics.jsonl");
  int step_rows = 0, val_rows = 0;
  for (const MetricsLogRow& r : log.rows) (r.validation ? val_rows : step_rows)++;
  ASSERT_GT(step_rows, 0);
  ASSERT_GT(val_rows, 0);
  const fs::path shot_curves = tmp.path() / "curves.png", state_curves = tmp.path() / "curves.json";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --model " + out.string() + " --device cpu --panel training " +
                           "--screenshot " + shot_curves.string() + " --state-json " + state_curves.string() +
                           " --size 1280x800",
                       tmp.path(), tmp.path() / "log_curves.txt"),
            0)
      << read_file_text(tmp.path() / "log_curves.txt");
  const Json curves = load_json_file(state_curves);
  EXPECT_EQ(curves["training"]["step_events"], step_rows);
  EXPECT_EQ(curves["training"]["validation_events"], val_rows);
  EXPECT_EQ(curves["training"]["last_step"], log.rows.back().step);
  const cv::Mat curves_img = read_color_image(shot_curves);
  EXPECT_GT(count_color(curves_img, {90, 180, 255}, 0), 100) << "no loss curve";
  EXPECT_GT(count_color(curves_img, {255, 110, 90}, 0), 20) << "no validation-error curve";

  // Browsing with that model: the predicted coordinate image is the model's own prediction of the frame.
  fs::path shot2 = tmp.path() / "predicted.png";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --model " + out.string() + " --device cpu --screenshot " +
                           shot2.string() + " --panel images --size 1280x800",
                       tmp.path(), tmp.path() / "log2.txt"),
            0)
      << read_file_text(tmp.path() / "log2.txt");
  cv::Mat img2 = read_color_image(shot2);
  Scene s = Scene::open(dir);
  Frame f = s.load(s.frames(Split::kTrain)[0]);
  Model model = Model::load(out, "cpu");
  ui::SceneGeometry g = ui::build_scene_geometry(dir, SceneOptions{}, ui::GeometryOptions{});
  cv::Mat predicted = ui::coords_to_rgb(model.predict(f.color), g.bounds);
  ASSERT_EQ(model.config().architecture, "local");
  ASSERT_EQ(model.predict(f.color).cols, 8);  // 64 / 8: the output stride
  // The tile shows the 8x6 prediction magnified to the 160x120 tile (nearest texel): compare the same.
  cv::Mat magnified;
  cv::resize(predicted, magnified, f.color.size(), 0, 0, cv::INTER_NEAREST);
  cv::Point at;
  const double match = best_match(img2, magnified, &at);
  EXPECT_LT(match, 0.03);
  // An error heat map is drawn beside it, with its colour bar (32 steps from heat_color(0.5 / 32)).
  EXPECT_GT(count_color(img2, ui::heat_color(0.5f / 32), 1), 30);
  // Discrimination: the ground-truth image is not what the predicted tile holds.
  cv::Mat tile = img2(cv::Rect(at.x, at.y, magnified.cols, magnified.rows));
  EXPECT_GT(best_match(tile, ui::coords_to_rgb(f.coords, g.bounds)), match);

  // Studio II with that model: the inspector's rows and the live localisation are the engine's evaluation
  // (evaluate_model, as `scr eval`), worst frame first; Figure 4 comes with the network.
  const fs::path figures = tmp.path() / "figures", state = tmp.path() / "model_tools.json";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --model " + out.string() + " --device cpu --panel inspector " +
                           "--evaluate --inspect-row 0 --export-figures " + figures.string() + " --live fast " +
                           "--screenshot " + (tmp.path() / "model_tools.png").string() + " --state-json " +
                           state.string() + " --size 1600x1000",
                       tmp.path(), tmp.path() / "log3.txt"),
            0)
      << read_file_text(tmp.path() / "log3.txt");
  const Json j = load_json_file(state);
  // The inspector's layout at 1600x1000 shows all five images of the frame whole.
  EXPECT_EQ(j["images_panel"]["tiles_whole"], 5) << j["images_panel"].dump();
  const EvaluationRun run = evaluate_model(s, model, EvaluationOptions{});
  ASSERT_EQ(j["inspector"]["rows"].size(), run.frames.size());
  auto bad = [](const FrameEvaluation& e) {
    return e.success ? std::max(e.rotation_deg / 5.0, e.translation_m / 0.05) : INFINITY;
  };
  size_t worst = 0;
  for (size_t i = 1; i < run.frames.size(); ++i)
    if (bad(run.frames[i].pose) > bad(run.frames[worst].pose)) worst = i;
  EXPECT_EQ(j["inspector"]["rows"][0]["frame"], run.frames[worst].pose.frame);
  for (const Json& row : j["inspector"]["rows"])
    for (const EvaluatedFrame& e : run.frames) {
      if (row["frame"] == e.pose.frame && e.pose.success) {
        EXPECT_NEAR(row["rotation_deg"].get<double>(), e.pose.rotation_deg, 1e-6) << e.pose.frame;
      }
    }
  ASSERT_EQ(j["live"]["results"].size(), run.frames.size());
  for (size_t i = 0; i < run.frames.size(); ++i) {
    EXPECT_EQ(j["live"]["results"][i]["frame"], run.frames[i].pose.frame);
    EXPECT_EQ(j["live"]["results"][i]["success"].get<bool>(), run.frames[i].pose.success);
    if (run.frames[i].pose.success) {
      EXPECT_NEAR(j["live"]["results"][i]["translation_m"].get<double>(), run.frames[i].pose.translation_m, 1e-6);
    }
  }
  EXPECT_TRUE(j["inspector"]["has_coordinates"].get<bool>());
  // So does the live layout.
  const fs::path live_state = tmp.path() / "live.json";
  ASSERT_EQ(run_studio("--scene " + dir.string() + " --model " + out.string() + " --device cpu --panel live " +
                           "--screenshot " + (tmp.path() / "live.png").string() + " --state-json " +
                           live_state.string() + " --size 1600x1000",
                       tmp.path(), tmp.path() / "log4.txt"),
            0)
      << read_file_text(tmp.path() / "log4.txt");
  EXPECT_EQ(load_json_file(live_state)["images_panel"]["tiles_whole"], 5);
  ASSERT_TRUE(fs::exists(figures / "figure4_coordinate_error.png"));
  EXPECT_LT(studio_test::mean_abs_diff(
                read_color_image(figures / "figure4_coordinate_error.png"),
                plot_histogram(run.coordinate_errors_m, 0.5, 50, "scene coordinate error (m)", s.name())),
            1.0);
}

TEST(studio, bad_path_and_broken_frame_are_messages_not_crashes) {
  if (!have_xvfb()) GTEST_SKIP() << "xvfb-run not installed";
  test::TempDir tmp;
  fs::path shot = tmp.path() / "shot.png";
  EXPECT_EQ(run_studio("--scene /no/such/scene --screenshot " + shot.string() + " --frames 2", tmp.path(),
                       tmp.path() / "log.txt"),
            0)
      << read_file_text(tmp.path() / "log.txt");
  ASSERT_TRUE(fs::exists(shot));
  cv::Mat img = read_color_image(shot);
  EXPECT_GT(count_color(img, kStatusRed, 0, cv::Rect(0, img.rows - 30, img.cols, 30)), 20)
      << "no message in the status bar";
  EXPECT_EQ(run_studio("--frobnicate", tmp.path(), tmp.path() / "log2.txt"), 2);

  // A scene whose first training frame's colour file is corrupt: the app shows the message and keeps going.
  fs::path broken = tmp.path() / "broken";
  fs::copy(scene(), broken, fs::copy_options::recursive);
  Scene s = Scene::open(broken);
  {
    std::ofstream bad(s.paths(s.frames(Split::kTrain)[0]).color, std::ios::binary | std::ios::trunc);
    bad << "not a png";
  }
  fs::path shot2 = tmp.path() / "broken.png";
  EXPECT_EQ(run_studio("--scene " + broken.string() + " --screenshot " + shot2.string() + " --size 1280x800",
                       tmp.path(), tmp.path() / "log3.txt"),
            0)
      << read_file_text(tmp.path() / "log3.txt");
  cv::Mat img2 = read_color_image(shot2);
  EXPECT_TRUE(not_blank(img2));
  EXPECT_GT(count_color(img2, kStatusRed, 0, cv::Rect(0, img2.rows - 30, img2.cols, 30)), 20);
  // The rest of the scene is still there: the 3D view has its cloud from the other training frames.
  EXPECT_GT(img2.total() - count_color(img2, {15, 18, 23}, 1), 1000u);
}

// The plain-data parts, without a window.

TEST(studio, coordinate_image_maps_the_box_to_rgb) {
  cv::Mat coords(1, 3, CV_32FC3);
  coords.at<cv::Vec3f>(0, 0) = {0, 0, 0};
  coords.at<cv::Vec3f>(0, 1) = {2, 1, 4};
  coords.at<cv::Vec3f>(0, 2) = {NAN, NAN, NAN};
  ui::Bounds3 b;
  b.min = {0, 0, 0};
  b.max = {2, 2, 4};
  cv::Mat rgb = ui::coords_to_rgb(coords, b);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 128, 255));
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 2), ui::kInvalidColor);
  cv::Mat err = ui::coordinate_error_m(coords, cv::Mat(1, 3, CV_32FC3, cv::Scalar(0, 0, 0)));
  EXPECT_FLOAT_EQ(err.at<float>(0, 0), 0.0f);
  EXPECT_NEAR(err.at<float>(0, 1), std::sqrt(21.0f), 1e-5);
  EXPECT_TRUE(std::isnan(err.at<float>(0, 2)));
}

TEST(studio, heat_colors_run_from_blue_through_green_to_red) {
  // Turbo's shape: blue-dominant at 0, green-dominant in the middle, red-dominant at 1; clamped outside [0, 1];
  // NaN is the invalid colour; colorize maps (v - lo) / (hi - lo) through the same table.
  const cv::Vec3b lo = ui::heat_color(0.0f), mid = ui::heat_color(0.5f), hi = ui::heat_color(1.0f);
  EXPECT_GT(lo[2], lo[0]);
  EXPECT_GT(mid[1], mid[0]);
  EXPECT_GT(mid[1], mid[2]);
  EXPECT_GT(hi[0], hi[2]);
  EXPECT_EQ(ui::heat_color(-3.0f), lo);
  EXPECT_EQ(ui::heat_color(7.0f), hi);
  EXPECT_EQ(ui::heat_color(NAN), ui::kInvalidColor);
  EXPECT_NE(ui::heat_color(0.25f), ui::heat_color(0.75f));
  cv::Mat values(1, 4, CV_32FC1);
  values.at<float>(0, 0) = 2.0f;
  values.at<float>(0, 1) = 3.0f;
  values.at<float>(0, 2) = 4.0f;
  values.at<float>(0, 3) = NAN;
  cv::Mat rgb = ui::colorize(values, 2.0f, 4.0f);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 0), lo);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 1), mid);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 2), hi);
  EXPECT_EQ(rgb.at<cv::Vec3b>(0, 3), ui::kInvalidColor);
}

TEST(studio, depth_from_coords_is_the_camera_z) {
  PinholeCamera cam{4, 3, 2, 2, 1.5, 1};
  Rigid3 world_from_cam(rotation_from_axis_angle({0.1, -0.2, 0.3}), {1, 2, 3});
  cv::Mat coords(3, 4, CV_32FC3);
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 4; ++u) {
      Eigen::Vector3d p = world_from_cam * cam.backproject(u, v, 1.0 + 0.5 * u);
      coords.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
    }
  cv::Mat d = ui::depth_from_coords(coords, world_from_cam);
  for (int u = 0; u < 4; ++u) EXPECT_NEAR(d.at<float>(1, u), 1.0 + 0.5 * u, 1e-5);
}

TEST(studio, orbit_camera_looks_at_the_box_and_moves) {
  ui::Bounds3 b;
  b.min = {-1, -2, 0};
  b.max = {3, 2, 2};
  ui::OrbitCamera cam;
  cam.reset(b, Eigen::Vector3f::UnitZ());
  Eigen::Matrix4f vp = cam.projection(1.5f) * cam.view();
  Eigen::Vector4f c = vp * Eigen::Vector4f(1, 0, 1, 1);  // the box centre lands in the middle of the image
  EXPECT_NEAR(c.x() / c.w(), 0.0, 1e-4);
  EXPECT_NEAR(c.y() / c.w(), 0.0, 1e-4);
  EXPECT_GT(cam.eye().z(), 1.0f);  // looking down from above
  // Every corner of the box is in view.
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector4f p(i & 1 ? b.max.x() : b.min.x(), i & 2 ? b.max.y() : b.min.y(), i & 4 ? b.max.z() : b.min.z(), 1);
    Eigen::Vector4f q = vp * p;
    EXPECT_LT(std::abs(q.x() / q.w()), 1.0f);
    EXPECT_LT(std::abs(q.y() / q.w()), 1.0f);
  }
  const float d0 = cam.distance();
  cam.zoom(2);
  EXPECT_LT(cam.distance(), d0);
  Eigen::Vector3f eye0 = cam.eye();
  cam.orbit(50, 0);
  EXPECT_NEAR((cam.eye() - cam.target()).norm(), cam.distance(), 1e-4);
  EXPECT_GT((cam.eye() - eye0).norm(), 0.1f);
  Eigen::Vector3f t0 = cam.target();
  cam.pan(30, 0, 400);
  EXPECT_GT((cam.target() - t0).norm(), 0.01f);
}

TEST(studio, frustum_has_apex_at_the_camera_centre) {
  ui::LineSet lines;
  Rigid3 world_from_cam(Eigen::Matrix3d::Identity(), {1, 2, 3});
  ui::add_frustum(lines, world_from_cam, PinholeCamera{}, 0.5f, {1, 2, 3});
  ASSERT_GE(lines.vertex_count(), 16u);
  EXPECT_EQ(lines.vertex_count() % 2, 0u);
  EXPECT_FLOAT_EQ(lines.xyz[0], 1.0f);  // the first segment starts at the centre
  EXPECT_FLOAT_EQ(lines.xyz[2], 3.0f);
  EXPECT_NEAR(lines.xyz[5], 3.5f, 1e-5);  // and ends on the image plane at 0.5 m
}

TEST(studio, scene_geometry_respects_the_budget_and_is_deterministic) {
  fs::path dir = scene();
  ui::GeometryOptions o;
  o.cloud.point_budget = 5000;
  ui::SceneGeometry a = ui::build_scene_geometry(dir, SceneOptions{}, o),
                    b = ui::build_scene_geometry(dir, SceneOptions{}, o);
  ASSERT_TRUE(a.error.empty()) << a.error;
  EXPECT_EQ(a.point_count(), 5000u);
  EXPECT_EQ(a.xyz, b.xyz);
  EXPECT_TRUE(a.complete);
  EXPECT_EQ(a.frames_used, 4);
  ASSERT_EQ(a.trajectories.size(), 2u);  // one training and one test sequence
  EXPECT_EQ(a.trajectories[0].positions.size(), 4u);
  EXPECT_GT(a.up.z(), 0.8f);  // the synthetic world is z-up
  for (size_t i = 0; i < a.point_count(); i += 97)
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(a.xyz[3 * i + c], a.bounds.min[c] - 0.5f);
      EXPECT_LE(a.xyz[3 * i + c], a.bounds.max[c] + 0.5f);
    }
  ui::SceneGeometry bad = ui::build_scene_geometry("/no/such/scene", SceneOptions{}, o);
  EXPECT_FALSE(bad.error.empty());
}

TEST(studio, recent_scenes_and_models_are_newest_first_without_duplicates) {
  test::TempDir tmp;
  fs::path file = tmp.path() / "scr" / "recent.json";
  ui::RecentItems r = ui::load_recent_items(file);
  EXPECT_TRUE(r.scenes.empty());
  EXPECT_TRUE(r.models.empty());
  ui::remember_recent(file, r, ui::RecentKind::kScene, "/a");
  ui::remember_recent(file, r, ui::RecentKind::kScene, "/b");
  ui::remember_recent(file, r, ui::RecentKind::kModel, "/m");
  ui::remember_recent(file, r, ui::RecentKind::kScene, "/a");
  EXPECT_EQ(ui::load_recent_scenes(file), (std::vector<std::string>{"/a", "/b"}));
  EXPECT_EQ(ui::load_recent_items(file).models, (std::vector<std::string>{"/m"}));  // kept beside the scenes
  for (int i = 0; i < 30; ++i) ui::remember_recent(file, r, ui::RecentKind::kScene, "/s" + std::to_string(i));
  EXPECT_EQ(ui::load_recent_scenes(file).size(), ui::kMaxRecent);
  EXPECT_EQ(ui::load_recent_items(file).models.size(), 1u);
}

}  // namespace scr
