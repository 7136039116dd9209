// The CUDA path: the same weights predict the same on the GPU and the CPU, a training run on the GPU
// lowers the loss, and checkpoints move between the devices both ways. Every case skips with a message where
// no CUDA device is usable (CPU machines and CI); scripts/gpu/run-on-device.sh runs them on a GPU machine.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <thread>

#include "common/test_support.h"
#include "net/model.h"
#include "train/training_session.h"

namespace scr {
namespace {

// Skips without a usable CUDA device, unless SCR_REQUIRE_CUDA=1 (the GPU run sets it): there a missing device
// is a failure, so that a build that cannot reach the GPU does not pass as "skipped".
#define SKIP_WITHOUT_CUDA()                                                                                  \
  if (!cuda_available()) {                                                                                   \
    const char* require = std::getenv("SCR_REQUIRE_CUDA");                                                   \
    if (require && std::string(require) == "1") FAIL() << "SCR_REQUIRE_CUDA=1 but no CUDA device is usable"; \
    GTEST_SKIP() << "no CUDA device is usable (this LibTorch build or machine has none)";                    \
  }

std::vector<TrainEvent> run_to_end(TrainingSession& s) {
  std::vector<TrainEvent> events;
  s.start();
  s.wait();
  while (auto e = s.poll()) events.push_back(*e);
  return events;
}

// Largest per-pixel coordinate difference between two predictions, and the standard deviation of the first's
// values (all pixels and channels).
std::pair<double, double> difference_and_spread(const cv::Mat& a, const cv::Mat& b) {
  double diff = 0, sum = 0, sum2 = 0;
  int64_t n = 0;
  for (int v = 0; v < a.rows; ++v)
    for (int u = 0; u < a.cols; ++u)
      for (int c = 0; c < 3; ++c) {
        const double x = a.at<cv::Vec3f>(v, u)[c], y = b.at<cv::Vec3f>(v, u)[c];
        diff = std::max(diff, std::abs(x - y));
        sum += x;
        sum2 += x * x;
        ++n;
      }
  const double mean = sum / n;
  return {diff, std::sqrt(std::max(0.0, sum2 / n - mean * mean))};
}

cv::Mat test_image(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));
  return img;
}

TrainRequest tiny_request(const fs::path& scene, const fs::path& out, const std::string& device, int steps) {
  TrainRequest req;
  req.scene_dir = scene;
  req.out_dir = out;
  req.options = TrainOptions::preset_options("cpu-table1");
  req.options.model.width = 0.25;
  req.options.model.levels = 7;
  req.options.warmup_steps = 10;
  req.options.loss_clamp_m = 0;
  req.options.replicas = 1;
  req.options.model.input_width = 64;
  req.options.model.input_height = 48;
  req.options.batch_size = 4;
  req.options.augment = false;
  req.options.max_steps = steps;
  req.options.log_every = 5;
  req.options.validate_every = 0;
  req.options.validation_frames = 4;
  req.options.checkpoint_every = 20;
  req.options.device = device;
  return req;
}

}  // namespace

// The same weights on both devices. Float32 on the GPU runs cuDNN's convolutions in TF32 by default
// (PyTorch's setting on Ampere and later: 10-bit mantissas, three bits more than bf16's 7; some 1e-2 of the
// values' size at the worst of 57,600 values after 25 layers, by a random-walk estimate), so the bound is 5 %
// of the output's standard deviation at the worst value (not float32 rounding; a different input image moves
// the output by some 30 % of its range); bf16 autocast 10 % of it
// (the CPU's bf16 measured 1.2 % worst on AMX, tests/net; another GPU kernel may accumulate differently).
// And bf16 must differ more than TF32 does: an autocast that silently stayed off would not.
TEST(cuda, forward_agrees_with_the_cpu) {
  SKIP_WITHOUT_CUDA();
  test::TempDir dir;
  ModelConfig config;
  config.width = 0.25;
  config.batch_norm = true;
  config.input_width = 160;
  config.input_height = 120;
  Model::create(config, "cpu", 3).save(dir.path());  // a CPU model, loaded on the GPU below
  Model cpu = Model::load(dir.path(), "cpu", "fp32");
  const cv::Mat img = test_image(160, 120);
  const cv::Mat ref = cpu.predict(img);
  double diff_fp32 = 0;
  for (const char* precision : {"fp32", "bf16"}) {
    Model gpu = Model::load(dir.path(), "cuda", precision);
    ASSERT_EQ(gpu.device(), "cuda");
    ASSERT_EQ(gpu.precision(), precision);
    auto [diff, spread] = difference_and_spread(ref, gpu.predict(img));
    std::printf("cuda %s vs cpu fp32: largest difference %.2e m, output std %.2e m (%.2f %%)\n", precision, diff,
                spread, 100 * diff / spread);
    EXPECT_GT(spread, 0);
    EXPECT_LT(diff, (precision[0] == 'f' ? 0.05 : 0.10) * spread) << precision;
    if (precision[0] == 'f')
      diff_fp32 = diff;
    else
      EXPECT_GT(diff, diff_fp32) << "bf16 no further from float32 than TF32: did autocast run?";
  }
}

TEST(cuda, training_lowers_the_loss) {
  SKIP_WITHOUT_CUDA();
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 24, 6, 11);
  for (const char* precision : {"fp32", "bf16"}) {
    TrainRequest req = tiny_request(scene, dir.path() / precision, "cuda", 250);
    req.options.model.batch_norm = true;
    req.options.precision = precision;
    TrainingSession s(req);
    auto events = run_to_end(s);
    ASSERT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << events.back().message;
    std::vector<double> losses;
    for (const auto& e : events)
      if (e.kind == TrainEvent::Kind::kStep) losses.push_back(e.loss);
    ASSERT_GE(losses.size(), 4u);
    std::printf("cuda %s tiny run: loss %.3f -> %.3f m\n", precision, losses.front(), losses.back());
    EXPECT_LT(losses.back(), 0.6 * losses.front()) << precision;
    EXPECT_EQ(load_json_file(req.out_dir / "model.json")["precision"], precision);
  }
}

// Written on the GPU, the weights predict the same on the CPU; the optimiser state resumes on the CPU and
// that run's checkpoint again on the GPU (both continue at their step, near the loss where they stopped).
TEST(cuda, checkpoints_move_between_gpu_and_cpu) {
  SKIP_WITHOUT_CUDA();
  test::TempDir dir;
  fs::path scene = test::small_synthetic_scene("room", 64, 48, 8, 4, 12);
  const fs::path out = dir.path() / "model";
  double first_loss = 0, last_loss = 0;
  for (auto [device, steps] : std::vector<std::pair<std::string, int>>{{"cuda", 40}, {"cpu", 80}, {"cuda", 120}}) {
    TrainRequest req = tiny_request(scene, out, device, steps);
    req.resume = steps > 40;
    TrainingSession s(req);
    auto events = run_to_end(s);
    ASSERT_EQ(events.back().kind, TrainEvent::Kind::kFinished) << device << ": " << events.back().message;
    EXPECT_EQ(events.back().step, steps);
    std::vector<double> losses;
    for (const auto& e : events)
      if (e.kind == TrainEvent::Kind::kStep) losses.push_back(e.loss);
    ASSERT_FALSE(losses.empty());
    if (steps == 40) first_loss = losses.front();
    if (steps > 40) {
      std::printf("resumed on %s at step %d: loss %.3f m (before %.3f m, the run began at %.3f m)\n", device.c_str(),
                  steps - 40, losses.front(), last_loss, first_loss);
      EXPECT_LT(losses.front(), 0.5 * (first_loss + last_loss)) << device;
    }
    last_loss = losses.back();
    // The folder's weights on the other device predict the same (to TF32's 5 % of the spread, as above).
    const cv::Mat img = test_image(64, 48);
    auto [diff, spread] = difference_and_spread(Model::load(out, "cpu", "fp32").predict(img),
                                                Model::load(out, "cuda", "fp32").predict(img));
    EXPECT_LT(diff, 0.05 * spread) << "written on " << device;
  }
}

}  // namespace scr
