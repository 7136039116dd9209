// Training: options, a tiny end-to-end run, checkpoint / resume, checkpoint sets, bad checkpoints, the model
// folder's lock and --force. Torch-free (the engine's TrainingSession interface and checkpoint_set.h are).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <map>
#include <thread>

#include "common/test_support.h"
#include "core/cpu_features.h"
#include "core/error.h"
#include "core/fs.h"
#include "reloc/relocalizer.h"
#include "train/checkpoint_set.h"
#include "train/training_session.h"

namespace scr {
namespace {

// Runs a session to its end; returns the events.
std::vector<TrainEvent> run_session(TrainingSession& s) {
  std::vector<TrainEvent> events;
  s.start();
  while (s.running() || events.empty() ||
         (events.back().kind != TrainEvent::Kind::kFinished && events.back().kind != TrainEvent::Kind::kStopped &&
          events.back().kind != TrainEvent::Kind::kFailed)) {
    if (auto e = s.poll()) {
      events.push_back(*e);
    } else if (!s.running()) {
      break;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  s.wait();
  while (auto e = s.poll()) events.push_back(*e);
  return events;
}

TrainOptions tiny_options() {
  TrainOptions o = TrainOptions::preset_options("cpu-table1");  // Table 1's network, a fixed number of steps
  o.model.width = 0.25;                                         // small and on one thread: the tests' runs take seconds
  // Table 1's 7 levels, as the tests' thresholds were set with (the preset's 4 at width 0.25 fit the tiny
  // scene more slowly: 150 steps take the loss from 2.62 to 1.65 m, not below 60 %). The precision test
  // below trains the preset's levels.
  o.model.levels = 7;
  // A short warm-up (the preset's 100 steps would be most of a short run).
  o.warmup_steps = 10;
  o.loss_clamp_m = 0;  // eq. 1: the losses compared below are eq. 1 either way
  o.replicas = 1;
  o.model.input_width = 64;
  o.model.input_height = 48;
  o.batch_size = 4;
  o.max_steps = 40;
  o.log_every = 5;
  o.validate_every = 0;
  o.validation_frames = 4;
  o.checkpoint_every = 20;
  o.workers = 2;
  o.device = "cpu";
  // fp32 whatever the CPU: these tests are not about the precision (the preset's "auto" is bf16 on a CPU with
  // avx512_bf16 or AMX, where the tests' fp32 bounds, such as the init model's 1e-4 m, do not hold). The
  // bf16 tests below ask for bf16 themselves.
  o.precision = "fp32";
  return o;
}

// A run on a tiny room that would go on for 100000 steps, into `dir`/model (tests stop it).
TrainRequest endless_request(const test::TempDir& dir) {
  TrainRequest req;
  req.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  req.options = tiny_options();
  req.options.max_steps = 100000;
  req.out_dir = dir.path() / "model";
  return req;
}

// Polls `s` until it reports step `step`; a failure event is a fatal test failure.
void run_until_step(TrainingSession& s, int64_t step) {
  for (int64_t seen = 0; seen < step;) {
    if (auto e = s.poll()) {
      if (e->kind == TrainEvent::Kind::kStep) seen = e->step;
      ASSERT_NE(e->kind, TrainEvent::Kind::kFailed) << e->message;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
}

// The tiny fitting run of the two tests below: 250 steps without augmentation, BatchNorm on. 250 steps: after
// 150 the loss stood at 57-61 % of the first (fp32 or bf16, channels-last or not: rounding alone moved it
// across the tests' 60 % bound); after 250 at 47-48 %.
TrainRequest tiny_fit_request(const fs::path& scene, const fs::path& out_dir) {
  TrainRequest req;
  req.scene_dir = scene;
  req.options = tiny_options();
  req.options.max_steps = 250;
  req.options.augment = false;
  req.options.model.batch_norm = true;
  req.out_dir = out_dir;
  return req;
}

// A 5-step run into `out_dir`, finished, with its checkpoint: the start of the bad-checkpoint tests.
TrainRequest finished_five_step_run(const fs::path& out_dir) {
  TrainRequest req;
  req.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  req.options = tiny_options();
  req.options.max_steps = 5;
  req.options.checkpoint_every = 5;
  req.out_dir = out_dir;
  TrainingSession s(req);
  auto events = run_session(s);
  EXPECT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
  return req;
}

// The folder of the set checkpoint.json names.
fs::path committed_set(const fs::path& out) {
  const auto m = training::read_checkpoint_manifest(out);
  EXPECT_TRUE(m.has_value()) << out;
  return m ? out / m->set : out;
}

// Records the set's files in checkpoint.json again after a test changed one (as someone who rewrites the
// manifest too would), so that the checks behind the manifest's are the ones that must refuse.
void reseal(const fs::path& out) {
  training::CheckpointManifest m = *training::read_checkpoint_manifest(out);
  for (auto& f : m.files) f = training::describe_checkpoint_file(out / m.set / f.name);
  save_json_file(out / training::kCheckpointManifest, m.to_json());
}

// A folder as scr wrote it before checkpoint sets: the four files beside each other, no checkpoint.json.
void make_pre_set_folder(const fs::path& out) {
  const fs::path set = committed_set(out);
  fs::remove(out / training::kCheckpointManifest);
  fs::remove_all(set);  // the folder's own links are the files now
}

// The run's error, "" when it did not fail.
std::string failure_of(const TrainRequest& req, std::vector<TrainEvent>* events = nullptr) {
  TrainingSession s(req);
  auto ev = run_session(s);
  if (events) *events = ev;
  return ev.back().kind == TrainEvent::Kind::kFailed ? ev.back().message : "";
}

std::string bytes_of(const fs::path& f) { return read_file_text(f); }

std::vector<std::string> metric_lines(const fs::path& dir) {
  std::ifstream in(dir / "metrics.jsonl");
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

}  // namespace

TEST(train, presets_and_options_check) {
  TrainOptions paper = TrainOptions::preset_options("paper");
  EXPECT_EQ(paper.batch_size, 16);
  EXPECT_DOUBLE_EQ(paper.learning_rate, 1e-4);
  EXPECT_DOUBLE_EQ(paper.epochs, 800);
  EXPECT_DOUBLE_EQ(paper.model.width, 1.0);
  EXPECT_EQ(paper.model.levels, 7);           // exactly Table 1
  EXPECT_DOUBLE_EQ(paper.loss_clamp_m, 0.0);  // eq. 1
  EXPECT_DOUBLE_EQ(paper.augmentation.p_3d, 0.5);
  // The paper's schedule: halved every 200 epochs.
  EXPECT_DOUBLE_EQ(paper.learning_rate_at(0, 1000, 160), 1e-4);
  EXPECT_DOUBLE_EQ(paper.learning_rate_at(200 * 10, 1000000, 160), 0.5e-4);  // 160 frames, batch 16: 10 steps/epoch
  EXPECT_DOUBLE_EQ(paper.learning_rate_at(600 * 10, 1000000, 160), 0.125e-4);
  EXPECT_EQ(paper.total_steps(160), 8000);
  EXPECT_THROW(TrainOptions::preset_options("gpu"), Error);
  TrainOptions bad = paper;
  bad.batch_size = 0;
  try {
    bad.check();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("batch_size"), std::string::npos);
  }
  // JSON round trip; unknown keys are errors.
  TrainOptions cpu = TrainOptions::preset_options("cpu");
  TrainOptions merged = paper;
  merged.merge_json(cpu.to_json(), "cfg");
  EXPECT_EQ(merged.to_json(), cpu.to_json());
  EXPECT_THROW(merged.merge_json(Json{{"learning_rat", 1}}, "cfg"), Error);
  // A config naming one augmentation range keeps the preset's other ranges (not the paper's defaults).
  TrainOptions wider = cpu;
  wider.merge_json(Json{{"augmentation", {{"translation_max_m", 0.6}}}}, "cfg");
  EXPECT_DOUBLE_EQ(wider.augmentation.translation_max_m, 0.6);
  EXPECT_DOUBLE_EQ(wider.augmentation.rotation_max_deg, cpu.augmentation.rotation_max_deg);
  EXPECT_NE(cpu.augmentation.rotation_max_deg, AugmentOptions{}.rotation_max_deg);  // the check above can fail
  EXPECT_THROW(wider.merge_json(Json{{"augmentation", {{"p_3d", 2.0}}}}, "cfg"), Error);
  EXPECT_THROW(wider.merge_json(Json{{"augmentation", {{"scal_min", 1.0}}}}, "cfg"), Error);
}

// The warm-up's rate is the same whatever the run's length, also for a run shorter than the warm-up (the GPU
// run's 100-step probe of a 200-step warm-up ran at the cosine's floor, 2 % of the rate, before this held).
TEST(train, warm_up_rate_does_not_depend_on_the_run_length) {
  TrainOptions o = TrainOptions::preset_options("cpu");
  o.warmup_steps = 200;
  for (int64_t step : {0, 50, 99, 199}) {
    const double long_run = o.learning_rate_at(step, 12000, 600);
    EXPECT_DOUBLE_EQ(o.learning_rate_at(step, 100, 600), long_run) << step;
    EXPECT_DOUBLE_EQ(long_run, o.learning_rate * (step + 1) / 200.0) << step;
  }
  EXPECT_DOUBLE_EQ(o.learning_rate_at(12000, 12000, 600), o.learning_rate * o.lr_min_factor);  // the floor at the end
}

TEST(train, tiny_run_lowers_the_loss_and_beats_the_centre) {
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 24, 6, 11);
  TrainRequest req = tiny_fit_request(scene, dir.path() / "model");
  TrainingSession s(req);
  auto events = run_session(s);
  ASSERT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
  std::vector<double> losses;
  for (const auto& e : events)
    if (e.kind == TrainEvent::Kind::kStep) losses.push_back(e.loss);
  ASSERT_GE(losses.size(), 4u);
  double first = losses.front(), last = losses.back();
  std::printf("tiny run: loss %.3f m -> %.3f m over %zu log lines\n", first, last, losses.size());
  EXPECT_LT(last, 0.6 * first);
  // On the training frames the model is far better than predicting the scene centre.
  Model m = Model::load(req.out_dir, "cpu");
  SceneOptions so;
  so.width = 64;
  so.height = 48;
  Scene sc = Scene::open(scene, so);
  double err_model = 0, err_centre = 0;
  int n = 0;
  for (const FrameId& id : sc.frames(Split::kTrain)) {
    Frame f = sc.load(id);
    cv::Mat p = m.predict(f.color);
    for (int v = 0; v < f.height(); ++v)
      for (int u = 0; u < f.width(); ++u) {
        if (!f.mask.at<uint8_t>(v, u)) continue;
        cv::Vec3f g = f.coords.at<cv::Vec3f>(v, u);
        cv::Vec3f c(static_cast<float>(m.config().centre.x()), static_cast<float>(m.config().centre.y()),
                    static_cast<float>(m.config().centre.z()));
        err_model += cv::norm(g - p.at<cv::Vec3f>(v, u));
        err_centre += cv::norm(g - c);
        ++n;
      }
  }
  std::printf("tiny run: mean training-frame error %.3f m (model) vs %.3f m (centre)\n", err_model / n, err_centre / n);
  EXPECT_LT(err_model, 0.6 * err_centre);
  // The metrics log has one line per log step and the config is saved with the model.
  EXPECT_GE(metric_lines(req.out_dir).size(), losses.size());
  // Each step line says where the steps' time went; forward and backward take some of it.
  int split_lines = 0;
  for (const std::string& l : metric_lines(req.out_dir)) {
    const Json j = Json::parse(l);
    if (!j.contains("loss")) continue;  // validation, budget and memory rows
    ASSERT_TRUE(j.contains("step_time_s")) << l;
    for (const char* k : {"wait", "prepare", "forward_backward", "optimiser", "sync"})
      EXPECT_GE(j["step_time_s"].at(k).get<double>(), 0.0) << k;
    EXPECT_GT(j["step_time_s"]["forward_backward"].get<double>(), 0.0);
    ++split_lines;
  }
  EXPECT_EQ(split_lines, static_cast<int>(losses.size()));
  Json model_json = load_json_file(req.out_dir / "model.json");
  EXPECT_EQ(model_json["train"]["max_steps"], 250);

  // The evaluation keeps what `scr eval --dump` writes, and scores the ground-truth pose on the solver's grid.
  EvaluationOptions eo;
  eo.keep_coords = true;
  std::vector<cv::Mat> sunk;  // what `scr eval --dump` is given
  EvaluationRun run =
      evaluate_model(sc, m, eo, {}, {}, [&](const EvaluatedFrame& e, const cv::Mat& p, const cv::Mat& t) {
        EXPECT_EQ(cv::norm(p, e.predicted, cv::NORM_INF), 0.0);
        EXPECT_EQ(t.size(), p.size());
        sunk.push_back(p);
      });
  ASSERT_FALSE(run.frames.empty());
  EXPECT_EQ(sunk.size(), run.frames.size());
  const auto& tests = sc.frames(Split::kTest);
  int with_inliers = 0;
  for (size_t i = 0; i < run.frames.size(); ++i) {
    const EvaluatedFrame& e = run.frames[i];
    Frame f = sc.load(tests[i]);
    ASSERT_EQ(e.pose.frame, tests[i].name());
    ASSERT_EQ(e.truth.size(), f.coords.size());
    ASSERT_EQ(e.predicted.size(), f.coords.size());
    EXPECT_EQ(cv::norm(e.predicted, m.predict(f.color), cv::NORM_INF), 0.0);
    for (int v = 0; v < f.height(); ++v)
      for (int u = 0; u < f.width(); ++u) {
        const cv::Vec3f a = e.truth.at<cv::Vec3f>(v, u), b = f.coords.at<cv::Vec3f>(v, u);
        if (std::isnan(b[0])) {
          EXPECT_TRUE(std::isnan(a[0]));
        } else {
          EXPECT_EQ(a, b);
        }
      }
    // The ground truth's inliers, counted here in double precision from the same grid.
    const PinholeCamera full = sc.full_camera(tests[i]);
    const Rigid3 cam_from_world = f.world_from_cam.inverse();
    int count = 0;
    for (const Correspondence& c : grid_correspondences(e.predicted, e.coords_camera, full, eo.grid)) {
      if (!is_usable(c)) continue;
      const Eigen::Vector3d p = cam_from_world.rotation * c.p_world + cam_from_world.translation;
      if (p.z() > 0 && (full.project(p) - c.pixel).norm() < eo.solver.ransac.inlier_threshold_px) ++count;
    }
    EXPECT_NEAR(e.truth_inliers, count, 2) << e.pose.frame;  // float scoring vs double at the threshold
    if (count > 0) ++with_inliers;
  }
  EXPECT_GT(with_inliers, 0);  // the count above is not trivially zero
  // Without keep_coords (as `scr eval --dump` runs) the sink still gets the images; the result holds none.
  eo.keep_coords = false;
  size_t calls = 0;
  EvaluationRun lean =
      evaluate_model(sc, m, eo, {}, {}, [&](const EvaluatedFrame& e, const cv::Mat& p, const cv::Mat& t) {
        EXPECT_TRUE(e.predicted.empty());
        ASSERT_LT(calls, sunk.size());
        EXPECT_EQ(cv::norm(p, sunk[calls], cv::NORM_INF), 0.0);
        EXPECT_EQ(t.size(), p.size());
        ++calls;
      });
  EXPECT_EQ(calls, lean.frames.size());
  EXPECT_EQ(calls, run.frames.size());
}

TEST(train, checkpoint_resume_continues_at_the_same_step) {
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  TrainRequest req;
  req.scene_dir = scene;
  req.options = tiny_options();
  req.options.max_steps = 20;  // a run of 20 steps: checkpoint at step 20
  req.out_dir = dir.path() / "model";
  {
    TrainingSession s(req);
    auto events = run_session(s);
    ASSERT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
  }
  Json state = load_json_file(req.out_dir / "train_state.json");
  EXPECT_EQ(state["step"], 20);
  // Resume with a longer run: it starts at step 20 from the saved optimiser state and ends at 40.
  req.options.max_steps = 40;
  req.resume = true;
  TrainingSession s2(req);
  auto events = run_session(s2);
  ASSERT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
  bool resumed = false;
  int64_t first_step = -1;
  for (const auto& e : events) {
    if (e.kind == TrainEvent::Kind::kMessage && e.message.find("resumed from") != std::string::npos) {
      resumed = true;
      EXPECT_NE(e.message.find("step 20"), std::string::npos) << e.message;
    }
    if (e.kind == TrainEvent::Kind::kStep && first_step < 0) first_step = e.step;
  }
  EXPECT_TRUE(resumed);
  EXPECT_EQ(first_step, 25);  // log_every 5: the first line after step 20
  EXPECT_EQ(events.back().step, 40);
  EXPECT_EQ(load_json_file(req.out_dir / "train_state.json")["step"], 40);
}

// Data parallel (replicas): without BatchNorm, two replicas with half the batch each take the same steps as
// one network with the whole batch (the gradients are summed, weighted by each share's valid pixels), up to
// float rounding. The trained model must also have moved well away from its initialisation, so the
// comparison is not between two untrained networks.
TEST(train, replicas_take_the_same_steps_as_one_network) {
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  auto train = [&](int replicas, int steps, const std::string& name, double ray_angle_weight = 0.0,
                   std::vector<TrainEvent>* events_out = nullptr, const std::string& precision = "fp32",
                   double loss_clamp_m = 0.0) {
    TrainRequest req;
    req.scene_dir = scene;
    req.options = tiny_options();
    req.options.model.batch_norm = false;
    req.options.model.width = 0.25;
    req.options.batch_size = 6;
    req.options.max_steps = steps;
    req.options.warmup_steps = 0;
    req.options.replicas = replicas;
    req.options.torch_threads = 1;
    req.options.ray_angle_weight = ray_angle_weight;
    req.options.precision = precision;  // fp32: the sums are exact up to float rounding
    req.options.loss_clamp_m = loss_clamp_m;
    req.out_dir = dir.path() / name;
    TrainingSession s(req);
    auto events = run_session(s);
    EXPECT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
    if (events_out) *events_out = events;
    return Model::load(req.out_dir, "cpu");
  };
  Model init = train(1, 1, "init");  // one step: close to the initialisation
  std::vector<TrainEvent> eq1_events;
  Model one = train(1, 6, "one", 0.0, &eq1_events);
  Model two = train(2, 6, "two");
  SceneOptions so;
  so.width = 64;
  so.height = 48;
  Frame f = Scene::open(scene, so).load(Scene::open(scene, so).frames(Split::kTrain)[0]);
  cv::Mat p0 = init.predict(f.color), p1 = one.predict(f.color), p2 = two.predict(f.color);
  double moved = cv::norm(p1, p0, cv::NORM_INF), differ = cv::norm(p2, p1, cv::NORM_INF);
  std::printf("replicas: training moved the prediction by up to %.4f m; 2 replicas vs 1 differ by up to %.2e m\n",
              moved, differ);
  EXPECT_GT(moved, 0.01);
  EXPECT_LT(differ, 1e-3 * moved);
  // The same with the ray angle term in the loss (each sample's camera centre travels with its share; the
  // tiny runs augment, so 3D samples have centres of their own): it changes the steps, equally for both.
  std::vector<TrainEvent> ray_events;
  Model ray_one = train(1, 6, "ray-one", 0.5, &ray_events);
  Model ray_two = train(2, 6, "ray-two", 0.5);
  cv::Mat r1 = ray_one.predict(f.color), r2 = ray_two.predict(f.color);
  std::printf("replicas with the ray angle term: differ by up to %.2e m; without the term by %.4f m\n",
              cv::norm(r2, r1, cv::NORM_INF), cv::norm(r1, p1, cv::NORM_INF));
  EXPECT_GT(cv::norm(r1, p1, cv::NORM_INF), 1e-2 * moved);
  EXPECT_LT(cv::norm(r2, r1, cv::NORM_INF), 1e-3 * moved);
  int logged = 0;
  for (const TrainEvent& e : ray_events)
    if (e.kind == TrainEvent::Kind::kStep) {
      EXPECT_GT(e.ray_angle_px, 0.0);
      EXPECT_GT(e.loss, 0.0);
      ++logged;
    }
  EXPECT_GT(logged, 0);
  // With the soft clamp (the cpu preset's 0.5 m; the tiny runs' errors are larger, so most pixels are beyond
  // it): other steps than eq. 1's, equal for both; the logged loss stays eq. 1 (the clamped one is smaller).
  std::vector<TrainEvent> clamp_events;
  Model clamp_one = train(1, 6, "clamp-one", 0.0, &clamp_events, "fp32", 0.5);
  Model clamp_two = train(2, 6, "clamp-two", 0.0, nullptr, "fp32", 0.5);
  const cv::Mat c1 = clamp_one.predict(f.color), c2 = clamp_two.predict(f.color);
  std::printf("replicas with the soft clamp: differ by up to %.2e m; from eq. 1's steps by %.4f m\n",
              cv::norm(c2, c1, cv::NORM_INF), cv::norm(c1, p1, cv::NORM_INF));
  EXPECT_GT(cv::norm(c1, p1, cv::NORM_INF), 1e-2 * moved);
  EXPECT_LT(cv::norm(c2, c1, cv::NORM_INF), 1e-3 * moved);
  double first_clamped = 0, first_eq1 = 0;
  for (const TrainEvent& e : clamp_events)
    if (e.kind == TrainEvent::Kind::kStep && first_clamped == 0) first_clamped = e.loss;
  for (const TrainEvent& e : eq1_events)
    if (e.kind == TrainEvent::Kind::kStep && first_eq1 == 0) first_eq1 = e.loss;
  // After 5 steps both log eq. 1 of nearly the same network (the clamped loss would be about half of it).
  EXPECT_GT(first_eq1, 1.0);
  EXPECT_NEAR(first_clamped, first_eq1, 0.15 * first_eq1);
  // In bf16 a share's convolutions round differently from the whole batch's (oneDNN blocks them by batch
  // size), so the two runs agree to bf16's rounding, not float's: measured 0.8 % of how far training moved
  // the prediction; bound 3 %.
  if (cpu_features().bf16()) {
    Model bf_one = train(1, 6, "bf-one", 0.0, nullptr, "bf16");
    Model bf_two = train(2, 6, "bf-two", 0.0, nullptr, "bf16");
    const cv::Mat b1 = bf_one.predict(f.color), b2 = bf_two.predict(f.color);
    std::printf("replicas in bf16: differ by up to %.2e m (%.2f %% of the movement)\n", cv::norm(b2, b1, cv::NORM_INF),
                100 * cv::norm(b2, b1, cv::NORM_INF) / moved);
    EXPECT_GT(cv::norm(b1, p0, cv::NORM_INF), 0.5 * moved);  // it trained
    EXPECT_LT(cv::norm(b2, b1, cv::NORM_INF), 0.03 * moved);
  }
  // More replicas than images in a batch is an options error, and so is a share of one image with
  // BatchNorm where the deepest layers are 1x1 (64x48).
  TrainOptions bad = tiny_options();
  bad.replicas = bad.batch_size + 1;
  EXPECT_THROW(bad.check(), Error);
  TrainOptions one_each = tiny_options();
  one_each.model.levels = 7;  // the deepest layers 1x1
  one_each.model.batch_norm = true;
  one_each.batch_size = 2;
  one_each.replicas = 2;
  try {
    one_each.check();
    FAIL() << "a one-image share with BatchNorm at 64x48 passed check()";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("batch_size"), std::string::npos) << e.what();
  }
  one_each.replicas = 1;
  EXPECT_NO_THROW(one_each.check());
  one_each.replicas = 2;
  one_each.model.levels = 4;  // the deepest layers 4x3: one image a share is enough
  EXPECT_NO_THROW(one_each.check());
  one_each.precision = "fp16";
  EXPECT_THROW(one_each.check(), Error);
}

TEST(train, stop_writes_a_checkpoint) {
  test::TempDir dir;
  TrainRequest req = endless_request(dir);
  TrainingSession s(req);
  s.start();
  run_until_step(s, 10);
  if (HasFatalFailure()) return;
  s.stop();
  s.wait();
  TrainEvent last;
  while (auto e = s.poll()) last = *e;
  EXPECT_EQ(last.kind, TrainEvent::Kind::kStopped);
  int64_t step = load_json_file(req.out_dir / "train_state.json")["step"];
  EXPECT_GE(step, 10);
  EXPECT_TRUE(fs::exists(req.out_dir / "weights.pt"));
}

TEST(train, corrupt_or_mismatched_checkpoint_is_a_clear_error) {
  test::TempDir dir;
  const TrainRequest req = finished_five_step_run(dir.path() / "model");
  ASSERT_TRUE(fs::exists(req.out_dir / "train_state.json"));
  // Another width than the checkpoint's.
  TrainRequest other = req;
  other.resume = true;
  other.options.max_steps = 10;
  other.options.model.width = req.options.model.width == 0.5 ? 0.25 : 0.5;
  {
    TrainingSession s(other);
    auto ev = run_session(s);
    ASSERT_EQ(ev.back().kind, TrainEvent::Kind::kFailed);
    EXPECT_NE(ev.back().message.find("mismatched checkpoint"), std::string::npos) << ev.back().message;
  }
  // A corrupt optimiser state: not the file checkpoint.json records; recorded again, not an optimiser state.
  write_file_atomic(committed_set(req.out_dir) / "checkpoint.pt", std::string("not a checkpoint"));
  TrainRequest again = req;
  again.resume = true;
  again.options.max_steps = 10;
  const std::string unrecorded = failure_of(again);
  EXPECT_NE(unrecorded.find("checkpoint.pt"), std::string::npos) << unrecorded;
  EXPECT_NE(unrecorded.find("checkpoint.json records"), std::string::npos) << unrecorded;
  reseal(req.out_dir);
  const std::string corrupt = failure_of(again);
  EXPECT_NE(corrupt.find("checkpoint.pt"), std::string::npos) << corrupt;
  EXPECT_NE(corrupt.find("cannot read optimiser state"), std::string::npos) << corrupt;
}

// A damaged step in train_state.json (issue 18: -100 crashed the loader with SIGSEGV; 1e15 "trained" in no
// time) is an error naming the file, as is a step past the run's length: in a checkpoint set (where the
// manifest's step must be the train state's, even with the manifest recorded again) and in a folder of
// before checkpoint sets (where the train state's own checks refuse it). Such a folder with a good train state
// still resumes, and its next checkpoint is a set.
TEST(train, a_bad_step_in_the_train_state_is_a_clear_error) {
  test::TempDir dir;
  const TrainRequest req = finished_five_step_run(dir.path() / "model");
  const fs::path state_file = committed_set(req.out_dir) / "train_state.json";
  ASSERT_TRUE(fs::exists(state_file));
  const Json good = load_json_file(state_file);
  TrainRequest again = req;
  again.resume = true;
  again.options.max_steps = 10;
  const std::vector<Json> bad_steps = {Json(-100), Json(1e15), Json("ten"), Json(2.5), Json(6), Json(4)};
  for (const Json& step : bad_steps) {
    Json state = good;
    state["step"] = step;
    save_json_file(state_file, state);
    reseal(req.out_dir);
    const std::string message = failure_of(again);
    EXPECT_NE(message.find("train_state.json"), std::string::npos) << step.dump() << ": " << message;
    EXPECT_NE(message.find("checkpoint.json says 5"), std::string::npos) << step.dump() << ": " << message;
  }
  save_json_file(state_file, good);
  reseal(req.out_dir);
  make_pre_set_folder(req.out_dir);
  for (const Json& step : bad_steps) {
    if (step == Json(4)) continue;  // a step of its own: Adam's state refuses it (below)
    Json state = good;
    state["step"] = step;
    save_json_file(req.out_dir / "train_state.json", state);
    const std::string message = failure_of(again);
    EXPECT_NE(message.find("train_state.json"), std::string::npos) << step.dump() << ": " << message;
  }
  Json four = good;
  four["step"] = 4;  // within the run, but Adam's state has taken 5 steps
  save_json_file(req.out_dir / "train_state.json", four);
  const std::string other_step = failure_of(again);
  EXPECT_NE(other_step.find("checkpoint.pt"), std::string::npos) << other_step;
  EXPECT_NE(other_step.find("taken 5 steps"), std::string::npos) << other_step;
  save_json_file(req.out_dir / "train_state.json", good);
  std::vector<TrainEvent> events;
  ASSERT_EQ(failure_of(again, &events), "");
  bool said = false;
  for (const TrainEvent& e : events) said |= e.message.find("before checkpoint sets") != std::string::npos;
  EXPECT_TRUE(said) << "no message that the folder's checkpoint could not be verified";
  EXPECT_EQ(training::read_checkpoint_manifest(req.out_dir)->step, 10);
}

// A checkpoint is one set: the files of one step in checkpoint-<step>/, named by checkpoint.json and linked into
// the model folder; the previous set goes once the next one is committed. What a kill during a write leaves
// (a set checkpoint.json does not name, temporaries, the folder's own files of another step) is removed or
// repaired when the next run starts, and the resume starts from the committed set.
TEST(train, a_checkpoint_is_one_set_named_by_its_manifest) {
  test::TempDir dir;
  TrainRequest req;
  req.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  req.options = tiny_options();
  req.options.max_steps = 10;
  req.options.checkpoint_every = 5;  // sets at 5 and 10
  req.out_dir = dir.path() / "model";
  ASSERT_EQ(failure_of(req), "");
  const fs::path& out = req.out_dir;
  const auto m = training::read_checkpoint_manifest(out);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->step, 10);
  EXPECT_EQ(m->total_steps, 10);
  EXPECT_EQ(m->set, "checkpoint-10");
  EXPECT_FALSE(fs::exists(out / "checkpoint-5"));  // superseded
  EXPECT_NO_THROW(training::verify_checkpoint_set(out, *m));
  for (const std::string& name : training::checkpoint_files())
    EXPECT_TRUE(fs::equivalent(out / name, out / m->set / name)) << name;
  EXPECT_EQ(load_json_file(out / "train_state.json")["step"], 10);
  EXPECT_EQ(Model::load(out, "cpu").parameter_count(), Model::load(out / m->set, "cpu").parameter_count());

  // A kill during the write of step 15's set, after it had replaced the folder's weights.pt (as a kill between
  // the links would): its set is uncommitted, temporaries of 35 MB each in the field.
  const fs::path torn = out / "checkpoint-15";
  fs::create_directories(torn);
  write_file_atomic(torn / "weights.pt", bytes_of(out / "weights.pt"));
  write_file_atomic(torn / "checkpoint.pt.tmp-999999-3", std::string(1000, 'x'));
  write_file_atomic(out / "checkpoint.pt.tmp-999999-4", std::string(1000, 'x'));
  write_file_atomic(out / "weights.pt.tmp-999998-0", std::string(1000, 'x'));
  write_file_atomic(out / "weights.pt", std::string("step 15's weights, cut short"));
  write_file_atomic(out / "notes.tmp-999999-5", std::string("not the run's: stays"));
  TrainRequest again = req;
  again.resume = true;
  again.options.max_steps = 12;
  std::vector<TrainEvent> events;
  ASSERT_EQ(failure_of(again, &events), "");
  bool removed = false, resumed = false;
  for (const TrainEvent& e : events) {
    removed |= e.message.find("removed 3 leftover(s)") != std::string::npos;
    resumed |= e.message.find("resumed from " + (out / "checkpoint-10").string() + " at step 10") != std::string::npos;
  }
  EXPECT_TRUE(removed);
  EXPECT_TRUE(resumed);
  EXPECT_FALSE(fs::exists(torn));
  EXPECT_FALSE(fs::exists(out / "checkpoint.pt.tmp-999999-4"));
  EXPECT_FALSE(fs::exists(out / "weights.pt.tmp-999998-0"));
  EXPECT_TRUE(fs::exists(out / "notes.tmp-999999-5"));
  EXPECT_EQ(training::read_checkpoint_manifest(out)->set, "checkpoint-12");
  EXPECT_FALSE(fs::exists(out / "checkpoint-10"));
  EXPECT_TRUE(fs::equivalent(out / "weights.pt", out / "checkpoint-12" / "weights.pt"));
  EXPECT_NO_THROW(Model::load(out, "cpu"));
}

// A set whose files are not the ones checkpoint.json records is refused, naming the file: another size,
// other content of the same size, a missing file, a manifest that points outside the folder.
TEST(train, a_set_that_is_not_the_committed_one_is_refused_naming_the_file) {
  test::TempDir dir;
  const TrainRequest req = finished_five_step_run(dir.path() / "model");
  const fs::path set = committed_set(req.out_dir);
  TrainRequest again = req;
  again.resume = true;
  again.options.max_steps = 10;
  const std::string weights = bytes_of(set / "weights.pt"), adam = bytes_of(set / "checkpoint.pt");
  const std::string state = bytes_of(set / "train_state.json"), manifest = bytes_of(req.out_dir / "checkpoint.json");

  write_file_atomic(set / "weights.pt", weights + "x");
  std::string m = failure_of(again);
  EXPECT_NE(m.find((set / "weights.pt").string()), std::string::npos) << m;
  EXPECT_NE(m.find("bytes, checkpoint.json records"), std::string::npos) << m;
  write_file_atomic(set / "weights.pt", weights);

  std::string flipped = adam;
  flipped[flipped.size() / 2] ^= 0x55;
  write_file_atomic(set / "checkpoint.pt", flipped);
  m = failure_of(again);
  EXPECT_NE(m.find((set / "checkpoint.pt").string()), std::string::npos) << m;
  EXPECT_NE(m.find("content CRC-32"), std::string::npos) << m;
  write_file_atomic(set / "checkpoint.pt", adam);

  fs::remove(set / "train_state.json");
  m = failure_of(again);
  EXPECT_NE(m.find((set / "train_state.json").string()), std::string::npos) << m;
  EXPECT_NE(m.find("missing"), std::string::npos) << m;
  write_file_atomic(set / "train_state.json", state);

  Json outside = Json::parse(manifest);
  outside["set"] = "../elsewhere";
  save_json_file(req.out_dir / "checkpoint.json", outside);
  m = failure_of(again);
  EXPECT_NE(m.find("checkpoint.json"), std::string::npos) << m;
  EXPECT_NE(m.find("'set'"), std::string::npos) << m;
  write_file_atomic(req.out_dir / "checkpoint.json", manifest);

  EXPECT_EQ(failure_of(again), "");  // the set as it was written resumes
}

// Issue 18: an optimiser state of another network width said "resumed ... at step 5" and then failed with a
// bare tensor-size error. It is refused before training, naming checkpoint.pt and the tensor, in a set whose
// manifest records it and in a folder of before checkpoint sets.
TEST(train, an_optimiser_state_of_another_width_is_refused_before_training) {
  test::TempDir dir;
  const TrainRequest a = finished_five_step_run(dir.path() / "a");
  TrainRequest b = a;
  b.out_dir = dir.path() / "b";
  b.options.model.width = 0.5;
  ASSERT_EQ(failure_of(b), "");
  const std::string wider = bytes_of(committed_set(b.out_dir) / "checkpoint.pt");
  write_file_atomic(committed_set(a.out_dir) / "checkpoint.pt", wider);
  reseal(a.out_dir);
  TrainRequest again = a;
  again.resume = true;
  again.options.max_steps = 10;
  for (bool sets : {true, false}) {
    if (!sets) {
      make_pre_set_folder(a.out_dir);
      write_file_atomic(a.out_dir / "checkpoint.pt", wider);
    }
    std::vector<TrainEvent> events;
    const std::string m = failure_of(again, &events);
    EXPECT_NE(m.find("checkpoint.pt"), std::string::npos) << m;
    EXPECT_NE(m.find("another network"), std::string::npos) << m;
    EXPECT_NE(m.find("has shape ["), std::string::npos) << m;
    for (const TrainEvent& e : events) {
      EXPECT_NE(e.kind, TrainEvent::Kind::kStep) << "trained before refusing";
      EXPECT_EQ(e.message.find("resumed from"), std::string::npos) << e.message;
    }
  }
}

// One writer per model folder: a second run into it fails naming the first's PID (here this process's), while
// the first runs on; a lock held by anyone else is refused the same way.
TEST(train, a_second_run_into_a_folder_is_refused_naming_the_first) {
  test::TempDir dir;
  TrainRequest req = endless_request(dir);
  TrainingSession first(req);
  first.start();
  run_until_step(first, 5);
  if (HasFatalFailure()) return;
  TrainRequest second = req;
  second.resume = true;
  const std::string m = failure_of(second);
  EXPECT_NE(m.find("PID " + std::to_string(::getpid())), std::string::npos) << m;
  EXPECT_NE(m.find(req.out_dir.string()), std::string::npos) << m;
  EXPECT_TRUE(first.running());
  first.stop();
  first.wait();
  TrainEvent last;
  while (auto e = first.poll()) last = *e;
  EXPECT_EQ(last.kind, TrainEvent::Kind::kStopped);
  {
    const FolderLock held(req.out_dir);
    EXPECT_NE(failure_of(second).find("PID " + std::to_string(::getpid())), std::string::npos);
  }
  second.options.max_steps = training::read_checkpoint_manifest(req.out_dir)->step + 2;
  EXPECT_EQ(failure_of(second), "");  // the lock went with its holder
}

// A new run into a folder that holds a model needs force (or resume); refused, the folder is as it was. With
// force the old model and its sets go before the new run writes, and the log starts again.
TEST(train, a_new_run_into_a_folder_with_a_model_needs_force) {
  test::TempDir dir;
  const TrainRequest req = finished_five_step_run(dir.path() / "model");
  const std::string manifest = bytes_of(req.out_dir / "checkpoint.json");
  const size_t rows = metric_lines(req.out_dir).size();
  TrainRequest fresh = req;
  fresh.options.max_steps = 3;
  fresh.options.checkpoint_every = 3;
  const std::string m = failure_of(fresh);
  EXPECT_NE(m.find("holds a model (model.json)"), std::string::npos) << m;
  EXPECT_NE(m.find("--force"), std::string::npos) << m;
  EXPECT_EQ(bytes_of(req.out_dir / "checkpoint.json"), manifest);
  EXPECT_EQ(metric_lines(req.out_dir).size(), rows);
  TrainRequest into_itself = fresh;
  into_itself.init_model = req.out_dir;
  EXPECT_NE(failure_of(into_itself).find("output folder"), std::string::npos);
  fresh.force = true;
  ASSERT_EQ(failure_of(fresh), "");
  EXPECT_EQ(training::read_checkpoint_manifest(req.out_dir)->set, "checkpoint-3");
  EXPECT_FALSE(fs::exists(req.out_dir / "checkpoint-5"));
  for (const std::string& l : metric_lines(req.out_dir)) EXPECT_LE(Json::parse(l)["step"].get<int>(), 3) << l;
}

// After a resume the metrics log goes on without repeating steps: the rows a killed run logged after its last
// checkpoint, and a row cut short, are dropped before the resumed run appends.
TEST(train, metrics_after_a_resume_do_not_repeat_steps) {
  test::TempDir dir;
  TrainRequest req;
  req.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  req.options = tiny_options();
  req.options.max_steps = 10;
  req.options.checkpoint_every = 5;
  req.options.log_every = 1;
  req.out_dir = dir.path() / "model";
  ASSERT_EQ(failure_of(req), "");
  {
    std::ofstream log(req.out_dir / "metrics.jsonl", std::ios::app);  // as a run killed at step 12 left it
    log << Json{{"step", 11}, {"loss", 1.0}}.dump() << '\n'
        << Json{{"step", 12}, {"loss", 1.0}}.dump() << '\n'
        << "{\"step\": 13, \"lo";
  }
  TrainRequest again = req;
  again.resume = true;
  again.options.max_steps = 15;
  std::vector<TrainEvent> events;
  ASSERT_EQ(failure_of(again, &events), "");
  bool said = false;
  for (const TrainEvent& e : events)
    said |= e.message.find("dropped 3 row(s) logged after step 10") != std::string::npos;
  EXPECT_TRUE(said);
  std::vector<int> steps;
  for (const std::string& l : metric_lines(req.out_dir)) {
    const Json j = Json::parse(l);                                  // every line parses
    if (j.contains("loss")) steps.push_back(j["step"].get<int>());  // the step rows
  }
  std::vector<int> expected(15);
  for (int i = 0; i < 15; ++i) expected[i] = i + 1;
  EXPECT_EQ(steps, expected);
}

TEST(train, init_model_starts_from_its_weights_at_another_input_size) {
  test::TempDir dir;
  // The first model is trained on one scene; the second run starts from it on another scene (other seed) at
  // another input size, so its saved scene centre says which it started from. No BatchNorm and a learning
  // rate of 1e-8: the second run's prediction stays the first model's (a fresh network's would not).
  TrainRequest first;
  first.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  first.options = tiny_options();
  first.options.model.batch_norm = false;
  first.options.max_steps = 5;
  first.out_dir = dir.path() / "first";
  {
    TrainingSession s(first);
    ASSERT_EQ(run_session(s).back().kind, TrainEvent::Kind::kFinished);
  }
  const Model a = Model::load(first.out_dir, "cpu");
  TrainRequest second;
  second.scene_dir = test::small_synthetic_scene("room", 96, 72, 8, 4, 13);
  second.options = tiny_options();
  second.options.model.batch_norm = false;
  second.options.model.input_width = 96;
  second.options.model.input_height = 72;
  second.options.max_steps = 3;
  second.options.learning_rate = 1e-8;
  second.init_model = first.out_dir;
  second.out_dir = dir.path() / "second";
  {
    TrainingSession s(second);
    auto ev = run_session(s);
    ASSERT_EQ(ev.back().kind, TrainEvent::Kind::kFinished) << ev.back().message;
  }
  const Model b = Model::load(second.out_dir, "cpu");
  EXPECT_EQ(b.config().input_width, 96);
  EXPECT_EQ(b.config().input_height, 72);
  EXPECT_EQ(b.config().centre, a.config().centre);
  const Json saved = load_json_file(second.out_dir / "model.json");
  EXPECT_EQ(saved.value("init_model", std::string()), fs::absolute(first.out_dir).string());
  EXPECT_FALSE(saved["train"].contains("init_model"));  // provenance, not an option a config passes on
  SceneOptions so;
  so.width = 96;
  so.height = 72;
  const Frame f = Scene::open(second.scene_dir, so).load(Scene::open(second.scene_dir, so).frames(Split::kTrain)[0]);
  TrainRequest fresh = second;
  fresh.init_model.clear();
  fresh.out_dir = dir.path() / "fresh";
  {
    TrainingSession s(fresh);
    ASSERT_EQ(run_session(s).back().kind, TrainEvent::Kind::kFinished);
  }
  const Model c = Model::load(fresh.out_dir, "cpu");
  EXPECT_NE(c.config().centre, a.config().centre);  // the centre check above can fail
  EXPECT_FALSE(load_json_file(fresh.out_dir / "model.json").contains("init_model"));
  // b is a's network: run at a's own input size (a copy of b's folder saying 64x48) it predicts what a
  // predicts, to the 1e-8 steps.
  const fs::path b64_dir = dir.path() / "second-at-64x48";
  fs::create_directories(b64_dir);
  fs::copy_file(second.out_dir / "weights.pt", b64_dir / "weights.pt");
  Json b64_json = saved;
  b64_json["model"]["input_width"] = 64;
  b64_json["model"]["input_height"] = 48;
  save_json_file(b64_dir / "model.json", b64_json);
  const Model b64 = Model::load(b64_dir, "cpu");
  const double same = cv::norm(b64.predict(f.color), a.predict(f.color), cv::NORM_INF);
  const double other = cv::norm(c.predict(f.color), b.predict(f.color), cv::NORM_INF);
  std::printf("init model: prediction differs from the init's by %.2e m; a fresh network's by %.3f m\n", same, other);
  EXPECT_LT(same, 1e-4);
  EXPECT_GT(other, 1e-2);
  // Another width than the init model's is a clear error naming its model.json; so is training into it.
  TrainRequest wider = second;
  wider.options.model.width = 0.5;
  wider.out_dir = dir.path() / "wider";
  {
    TrainingSession s(wider);
    auto ev = run_session(s);
    ASSERT_EQ(ev.back().kind, TrainEvent::Kind::kFailed);
    EXPECT_NE(ev.back().message.find("model.json"), std::string::npos) << ev.back().message;
    EXPECT_NE(ev.back().message.find("width"), std::string::npos) << ev.back().message;
  }
  TrainRequest into = second;
  into.out_dir = first.out_dir;
  TrainingSession s(into);
  auto ev = run_session(s);
  ASSERT_EQ(ev.back().kind, TrainEvent::Kind::kFailed);
  EXPECT_NE(ev.back().message.find("output folder"), std::string::npos) << ev.back().message;
}

}  // namespace scr

namespace scr {

// A time budget ends the run when its time is spent, with a checkpoint, and the schedule fitted to the steps
// that fit ends at its last rate there. The clock is the test's: 0.05 s each time the loop reads it.
TEST(train, time_budget_ends_the_run_at_the_budget_with_the_schedules_last_rate) {
  test::TempDir dir;
  TrainRequest req;
  req.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  req.options = tiny_options();
  req.options.minutes = 0.05;      // 3 s of the test's clock
  req.options.max_steps = 100000;  // only the provisional length: the budget decides
  req.options.checkpoint_every = 1000;
  req.out_dir = dir.path() / "model";
  auto reads = std::make_shared<std::atomic<int64_t>>(0);
  req.clock = [reads] { return 0.05 * static_cast<double>((*reads)++); };
  TrainingSession s(req);
  const std::vector<TrainEvent> ev = run_session(s);
  ASSERT_EQ(ev.back().kind, TrainEvent::Kind::kFinished) << ev.back().message;
  const int64_t steps = ev.back().step;
  std::vector<const TrainEvent*> logged;
  for (const TrainEvent& e : ev)
    if (e.kind == TrainEvent::Kind::kStep) logged.push_back(&e);
  ASSERT_FALSE(logged.empty());
  const TrainEvent& last = *logged.back();
  std::printf("time budget: %lld steps in %.2f s of the test's clock, last rate %.3g\n", static_cast<long long>(steps),
              last.used_s, last.learning_rate);
  // Each step reads the clock at least once, so at most 60 fit into the 3 s; the loader and the checkpoint take a
  // few reads of their own.
  EXPECT_GT(steps, 20);
  EXPECT_LE(steps, 60);
  EXPECT_EQ(last.step, steps);
  EXPECT_EQ(last.total_steps, steps);
  EXPECT_DOUBLE_EQ(last.budget_s, 3.0);
  EXPECT_GE(last.used_s, 3.0);
  // The last step ran at (about) the schedule's last rate: not above its rate two steps before the end.
  const TrainOptions& o = req.options;
  EXPECT_LE(last.learning_rate, o.learning_rate_at(steps - 2, steps, 8) + 1e-12);
  EXPECT_GE(last.learning_rate, o.learning_rate * o.lr_min_factor - 1e-12);
  // The checkpoint at the budget: its step, the planned length, the seconds used; model.json records the budget.
  const Json state = load_json_file(req.out_dir / "train_state.json");
  EXPECT_EQ(state["step"], steps);
  EXPECT_EQ(state["total_steps"], steps);
  EXPECT_GE(state["elapsed_s"].get<double>(), 3.0);
  const Json model = load_json_file(req.out_dir / "model.json");
  ASSERT_TRUE(model.contains("budget"));
  EXPECT_EQ(model["budget"]["minutes"], 0.05);
  EXPECT_EQ(model["budget"]["steps"], steps);
  EXPECT_GT(model["budget"]["steps_per_s"].get<double>(), 0.0);
  EXPECT_EQ(model["train"]["minutes"], 0.05);  // the option, not the steps it led to
  // A resume of the spent run trains nothing and keeps the model.
  TrainRequest again = req;
  again.resume = true;
  TrainingSession s2(again);
  const std::vector<TrainEvent> ev2 = run_session(s2);
  ASSERT_EQ(ev2.back().kind, TrainEvent::Kind::kFinished) << ev2.back().message;
  EXPECT_EQ(ev2.back().step, steps);
}

// The cpu preset's local network and head phase, made small: the loss falls, the head phase runs and is
// recorded, and a run stopped part way and resumed ends with the very model of a run that was not (the same
// predictions to the bit, the same loss at every logged step).
TEST(train, local_network_tiny_run_lowers_the_loss_and_resumes_bit_equal) {
  test::TempDir dir;
  TrainRequest req;
  req.scene_dir = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  req.options = TrainOptions::preset_options("cpu");
  ASSERT_EQ(req.options.model.architecture, "local");
  req.options.minutes = 0;  // steps, so that the two runs are the same run
  req.options.max_steps = 100;
  req.options.model.width = 0.25;
  req.options.model.input_width = 64;
  req.options.model.input_height = 48;
  req.options.batch_size = 4;
  req.options.torch_threads = 1;
  req.options.workers = 1;
  req.options.precision = "fp32";
  req.options.warmup_steps = 5;
  req.options.loss_clamp_m = 0;  // eq. 1 itself: at this scene's 2 m start the soft clamp's pull is weak
  req.options.log_every = 5;
  req.options.validate_every = 0;
  req.options.validation_frames = 4;
  req.options.checkpoint_every = 1000;
  req.options.buffer_views = 16;
  req.options.head_steps = 30;
  req.options.head_batch = 256;
  req.options.device = "cpu";
  req.out_dir = dir.path() / "straight";
  std::vector<TrainEvent> ev;
  {
    TrainingSession s(req);
    ev = run_session(s);
  }
  ASSERT_EQ(ev.back().kind, TrainEvent::Kind::kFinished) << ev.back().message;
  EXPECT_EQ(ev.back().step, 100 + 30);
  std::vector<double> first_phase;
  bool head_message = false;
  for (const TrainEvent& e : ev) {
    if (e.kind == TrainEvent::Kind::kStep && e.step <= 100) first_phase.push_back(e.loss);
    if (e.kind == TrainEvent::Kind::kMessage && e.message.rfind("head phase: 30 steps", 0) == 0) head_message = true;
  }
  ASSERT_GE(first_phase.size(), 6u);
  // The mean of the first and of the last three logged losses (each already a mean over 5 steps).
  const double first = (first_phase[0] + first_phase[1] + first_phase[2]) / 3;
  const size_t n = first_phase.size();
  const double last = (first_phase[n - 1] + first_phase[n - 2] + first_phase[n - 3]) / 3;
  std::printf("local network: loss %.3f -> %.3f m over 100 steps\n", first, last);
  EXPECT_LT(last, 0.7 * first);
  EXPECT_TRUE(head_message);
  const Json state = load_json_file(req.out_dir / "train_state.json");
  EXPECT_EQ(state["step"], 100);
  EXPECT_EQ(state["head_steps"], 30);
  EXPECT_TRUE(state["complete"].get<bool>());

  TrainRequest again = req;
  again.out_dir = dir.path() / "resumed";
  {
    TrainingSession s(again);
    s.start();
    run_until_step(s, 20);
    if (HasFatalFailure()) return;
    s.stop();
    s.wait();
  }
  const int64_t stopped_at = load_json_file(again.out_dir / "train_state.json")["step"];
  EXPECT_LT(stopped_at, 100);
  EXPECT_FALSE(load_json_file(again.out_dir / "train_state.json")["complete"].get<bool>());
  again.resume = true;
  {
    TrainingSession s(again);
    const std::vector<TrainEvent> ev2 = run_session(s);
    ASSERT_EQ(ev2.back().kind, TrainEvent::Kind::kFinished) << ev2.back().message;
  }
  std::printf("stopped at step %lld, resumed\n", static_cast<long long>(stopped_at));
  const Model a = Model::load(req.out_dir, "cpu"), b = Model::load(again.out_dir, "cpu");
  const Scene scene = Scene::open(req.scene_dir, [] {
    SceneOptions so;
    so.width = 64;
    so.height = 48;
    return so;
  }());
  for (const FrameId& id : scene.frames(Split::kTest)) {
    const Frame f = scene.load(id);
    EXPECT_EQ(cv::norm(a.predict(f.color), b.predict(f.color), cv::NORM_INF), 0.0) << id.name();
  }
  auto losses = [](const fs::path& metrics) {
    std::map<int64_t, double> by_step;
    std::ifstream in(metrics);
    for (std::string line; std::getline(in, line);) {
      const Json j = Json::parse(line);
      if (j.contains("loss")) by_step[j["step"].get<int64_t>()] = j["loss"].get<double>();
    }
    return by_step;
  };
  // A row is the mean since the last one: the one whose steps straddle the resume covers fewer steps there.
  std::map<int64_t, double> la = losses(req.out_dir / "metrics.jsonl"), lb = losses(again.out_dir / "metrics.jsonl");
  for (auto* l : {&la, &lb})
    for (int64_t k = stopped_at + 1; k <= stopped_at + req.options.log_every; ++k) l->erase(k);
  EXPECT_GE(la.size(), 15u);
  EXPECT_EQ(la, lb);
  // And a resume of the finished run trains nothing.
  {
    TrainingSession s(again);
    const std::vector<TrainEvent> ev3 = run_session(s);
    ASSERT_EQ(ev3.back().kind, TrainEvent::Kind::kFinished) << ev3.back().message;
    EXPECT_EQ(ev3.back().step, 100 + 30);
  }
  EXPECT_EQ(cv::norm(Model::load(again.out_dir, "cpu").predict(scene.load(scene.frames(Split::kTest)[0]).color),
                     b.predict(scene.load(scene.frames(Split::kTest)[0]).color), cv::NORM_INF),
            0.0);
}

// bf16 training (autocast) learns as fp32 training does on the same tiny run, and records its precision.
TEST(train, bf16_tiny_run_lowers_the_loss_as_fp32_does) {
  if (!cpu_features().bf16()) GTEST_SKIP() << "this CPU reports no bf16 support (" << cpu_features().describe() << ")";
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 24, 6, 11);
  auto run = [&](const std::string& precision, std::vector<double>& losses) {
    TrainRequest req = tiny_fit_request(scene, dir.path() / precision);
    req.options.precision = precision;
    TrainingSession s(req);
    auto events = run_session(s);
    EXPECT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
    bool said = false;
    for (const auto& e : events) {
      if (e.kind == TrainEvent::Kind::kStep) losses.push_back(e.loss);
      if (e.kind == TrainEvent::Kind::kMessage && e.message.rfind("precision " + precision, 0) == 0) said = true;
    }
    EXPECT_TRUE(said) << "no 'precision " << precision << "' message";
    EXPECT_EQ(load_json_file(req.out_dir / "model.json")["precision"], precision);
    EXPECT_EQ(Model::load(req.out_dir, "cpu").precision(), precision);  // predicts as it trained
  };
  std::vector<double> l32, l16;
  run("fp32", l32);
  run("bf16", l16);
  ASSERT_GE(l32.size(), 4u);
  ASSERT_EQ(l16.size(), l32.size());
  std::printf("tiny run: fp32 loss %.3f -> %.3f m, bf16 %.3f -> %.3f m\n", l32.front(), l32.back(), l16.front(),
              l16.back());
  EXPECT_LT(l16.back(), 0.6 * l16.front());
  EXPECT_LT(l16.back(), 1.5 * l32.back());  // not far behind fp32 after the same 250 steps
  EXPECT_NE(l16.back(), l32.back());        // and not fp32 under another name
}

// A checkpoint written in bf16 resumes in fp32 and that one again in bf16: the weights and Adam state are
// float32 whatever the precision, so the run goes on where it was (the loss after a resume continues the
// curve instead of starting over).
TEST(train, checkpoint_resumes_across_precisions) {
  if (!cpu_features().bf16()) GTEST_SKIP() << "this CPU reports no bf16 support (" << cpu_features().describe() << ")";
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  TrainRequest req;
  req.scene_dir = scene;
  req.options = tiny_options();
  req.options.augment = false;
  req.options.model.levels = TrainOptions::preset_options("cpu-table1").model.levels;
  req.out_dir = dir.path() / "model";
  double first_loss = 0, last_loss = 0;
  for (auto [precision, steps] : std::vector<std::pair<std::string, int>>{{"bf16", 40}, {"fp32", 80}, {"bf16", 120}}) {
    req.options.precision = precision;
    req.options.max_steps = steps;
    req.resume = steps > 40;
    TrainingSession s(req);
    auto events = run_session(s);
    ASSERT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
    EXPECT_EQ(events.back().step, steps);
    std::vector<double> losses;
    for (const auto& e : events)
      if (e.kind == TrainEvent::Kind::kStep) losses.push_back(e.loss);
    ASSERT_FALSE(losses.empty());
    if (steps == 40) first_loss = losses.front();
    if (steps > 40) {
      std::printf("resumed in %s at step %d: loss %.3f m (before %.3f m, the run began at %.3f m)\n", precision.c_str(),
                  steps - 40, losses.front(), last_loss, first_loss);
      EXPECT_LT(losses.front(), 0.5 * (first_loss + last_loss));  // near where it stopped, not at the start
    }
    last_loss = losses.back();
    EXPECT_EQ(load_json_file(req.out_dir / "model.json")["precision"], precision);
  }
}

}  // namespace scr
