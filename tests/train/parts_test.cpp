// The parts of a training run (train/training_parts.h) on their own: batching is deterministic whatever the
// number of loader threads, a checkpoint written by Checkpointer is what start_run resumes from, and Adam's
// state is checked against the network it is loaded for.
// This test touches tensors, so it includes the torch-side header as engine/train does.
#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "common/test_support.h"
#include "train/training_parts.h"

namespace scr {
namespace {

TrainOptions small_options() {
  TrainOptions o = TrainOptions::preset_options("cpu-table1");
  o.model.width = 0.25;
  o.model.levels = 5;
  o.replicas = 1;
  o.model.input_width = 64;
  o.model.input_height = 48;
  o.batch_size = 4;
  o.device = "cpu";
  return o;
}

std::unique_ptr<FrameStore> frames_of(const fs::path& scene_dir, const TrainOptions& o) {
  SceneOptions so;
  so.width = o.model.input_width;
  so.height = o.model.input_height;
  Scene scene = Scene::open(scene_dir, so);
  std::vector<std::string> said;
  auto frames = training::load_training_frames(
      scene, o, [] { return false; }, [&](const std::string& m) { said.push_back(m); });
  EXPECT_EQ(said.size(), 2u);
  EXPECT_NE(said.at(0).find("64x48"), std::string::npos) << said.at(0);
  const std::string all = std::to_string(frames->size());
  EXPECT_NE(said.at(1).find(all + " of " + all + " training frames in memory"), std::string::npos) << said.at(1);
  return frames;
}

}  // namespace

TEST(train_parts, batches_are_the_same_whatever_the_loader_threads) {
  const fs::path dir = test::small_synthetic_scene("room", 64, 48, 6, 2, 31);
  TrainOptions o = small_options();
  const std::unique_ptr<FrameStore> store = frames_of(dir, o);
  const FrameStore& frames = *store;
  ASSERT_EQ(frames.size(), 6u);
  const Eigen::Vector3d centre = frames.mean_coordinate();
  std::vector<training::Batch> one, three;
  {
    o.workers = 1;
    training::BatchLoader loader(frames, o, 3, centre, false);  // from step 3, as a resumed run
    for (int s = 0; s < 5; ++s) one.push_back(loader.take());
  }
  {
    o.workers = 3;
    training::BatchLoader loader(frames, o, 3, centre, false);
    for (int s = 0; s < 5; ++s) three.push_back(loader.take());
  }
  for (int s = 0; s < 5; ++s) {
    EXPECT_EQ(one[s].colors.sizes(), torch::IntArrayRef({4, 3, 48, 64}));
    EXPECT_TRUE(torch::equal(one[s].colors, three[s].colors)) << s;
    EXPECT_TRUE(torch::equal(one[s].target, three[s].target)) << s;
    EXPECT_TRUE(torch::equal(one[s].mask, three[s].mask)) << s;
    EXPECT_TRUE(torch::equal(one[s].cam_centres, three[s].cam_centres)) << s;
    EXPECT_TRUE(torch::equal(one[s].focals_px, three[s].focals_px)) << s;
  }
  EXPECT_FALSE(torch::equal(one[0].colors, one[1].colors));  // augmented samples of other frames
}

// Crops: each sample a window of an augmented view on the output grid, its labels the view's own cut out; a
// step takes batch / crops_per_view views, the same views a whole-view loader of that batch takes.
TEST(train_parts, crops_are_windows_of_the_views_a_whole_view_batch_holds) {
  const fs::path dir = test::small_synthetic_scene("room", 64, 48, 6, 2, 31);
  TrainOptions whole = small_options();
  whole.model.architecture = "local";  // output stride 8: 8 x 6 outputs of a 64x48 view
  whole.batch_size = 2;
  whole.workers = 1;
  TrainOptions cropped = whole;
  cropped.crop_width = 32;
  cropped.crop_height = 24;
  cropped.crops_per_view = 3;
  cropped.batch_size = 6;
  ASSERT_NO_THROW(cropped.check());
  EXPECT_EQ(cropped.views_per_step(), 2);
  const std::unique_ptr<FrameStore> store = frames_of(dir, whole);
  const Eigen::Vector3d centre = store->mean_coordinate();
  training::BatchLoader a(*store, whole, 0, centre, false), b(*store, cropped, 0, centre, false);
  for (int step = 0; step < 3; ++step) {
    const training::Batch views = a.take(), crops = b.take();
    ASSERT_EQ(crops.colors.sizes(), torch::IntArrayRef({6, 3, 24, 32}));
    ASSERT_EQ(crops.target.sizes(), torch::IntArrayRef({6, 3, 3, 4}));
    int placed = 0;
    std::set<std::pair<int, int>> places;
    for (int k = 0; k < 6; ++k) {
      const int view = k / 3;  // crops 0-2 of view 0, 3-5 of view 1
      EXPECT_TRUE(torch::equal(crops.cam_centres[k], views.cam_centres[view])) << k;
      for (int gy = 0; gy <= 3; ++gy)
        for (int gx = 0; gx <= 4; ++gx) {
          const bool colour = torch::equal(
              crops.colors[k], views.colors[view].slice(1, gy * 8, gy * 8 + 24).slice(2, gx * 8, gx * 8 + 32));
          const bool labels =
              torch::equal(crops.target[k], views.target[view].slice(1, gy, gy + 3).slice(2, gx, gx + 4));
          const bool mask = torch::equal(crops.mask[k], views.mask[view].slice(1, gy, gy + 3).slice(2, gx, gx + 4));
          if (colour && labels && mask) {
            ++placed;
            places.insert({step * 10 + gx, gy});
            gy = gx = 99;  // found
          }
        }
    }
    EXPECT_EQ(placed, 6) << "step " << step << ": a crop is not a window of its view on the output grid";
    EXPECT_GT(places.size(), 1u);  // not one place for all
  }
  // What crops need: the local network, multiples of the stride, inside the input, whole views per step.
  TrainOptions bad = cropped;
  bad.crop_width = 30;
  EXPECT_NE(test::error_of([&] { bad.check(); }).find("multiples of 8"), std::string::npos);
  bad = cropped;
  bad.crop_height = 56;
  EXPECT_NE(test::error_of([&] { bad.check(); }).find("inside the input"), std::string::npos);
  bad = cropped;
  bad.batch_size = 5;
  EXPECT_NE(test::error_of([&] { bad.check(); }).find("multiple of crops_per_view"), std::string::npos);
  bad = cropped;
  bad.model.architecture = "table1";
  EXPECT_NE(test::error_of([&] { bad.check(); }).find("local network"), std::string::npos);
}

// The memory budget changes where a frame comes from (memory, or the scene and the cache again), never the
// batch: two of six frames resident give the batches all six resident give.
TEST(train_parts, batches_are_the_same_whatever_the_frames_memory_budget) {
  const fs::path dir = test::small_synthetic_scene("room", 64, 48, 6, 2, 31);
  test::TempDir tmp;
  TrainOptions o = small_options();
  SceneOptions so;
  so.width = o.model.input_width;
  so.height = o.model.input_height;
  so.cache_dir = tmp.path() / "cache";
  const Scene scene = Scene::open(dir, so);
  const FrameStore all(scene, scene.frames(Split::kTrain), int64_t{1} << 30);
  ASSERT_EQ(all.resident_frames(), 6u);
  const FrameStore two(scene, scene.frames(Split::kTrain), 2 * all.bytes_per_frame() + 100);
  ASSERT_EQ(two.resident_frames(), 2u);
  EXPECT_LE(two.resident_bytes(), 2 * all.bytes_per_frame() + 100);
  EXPECT_EQ(two.mean_coordinate(), all.mean_coordinate());
  std::vector<training::Batch> a, b;
  {
    training::BatchLoader loader(all, o, 0, all.mean_coordinate(), false);
    for (int s = 0; s < 4; ++s) a.push_back(loader.take());
  }
  {
    training::BatchLoader loader(two, o, 0, all.mean_coordinate(), false);
    for (int s = 0; s < 4; ++s) b.push_back(loader.take());
  }
  EXPECT_EQ(all.reads(), 0);
  EXPECT_GT(two.reads(), 0);  // the four frames not in memory were read again
  for (int s = 0; s < 4; ++s) {
    EXPECT_TRUE(torch::equal(a[s].colors, b[s].colors)) << s;
    EXPECT_TRUE(torch::equal(a[s].target, b[s].target)) << s;
    EXPECT_TRUE(torch::equal(a[s].mask, b[s].mask)) << s;
  }
}

TEST(train_parts, a_checkpoint_is_what_start_run_resumes) {
  test::TempDir tmp;
  const fs::path dir = test::small_synthetic_scene("room", 64, 48, 6, 2, 31);
  TrainRequest req;
  req.scene_dir = dir;
  req.out_dir = tmp.path() / "model";
  req.options = small_options();
  fs::create_directories(req.out_dir);
  const std::unique_ptr<FrameStore> store = frames_of(dir, req.options);
  const FrameStore& frames = *store;
  const training::MessageFn quiet = [](const std::string&) {};
  training::RunStart fresh = training::start_run(req, frames, quiet);
  EXPECT_FALSE(fresh.resumed);
  EXPECT_EQ(fresh.step, 0);
  // One step, so that Adam has state, then the checkpoint of step 1: a set, committed by checkpoint.json,
  // its files linked into the model folder.
  training::StepRunner runner(*fresh.model.impl(), req.options, quiet);
  training::BatchLoader loader(frames, req.options, 0, fresh.model.config().centre, false);
  training::TimeSplit split;
  runner.step(loader.take(), *fresh.adam, 1e-3, split, [](double&) {});
  training::Checkpointer checkpointer(req.out_dir, Json::object(), req.options.to_json());
  EXPECT_EQ(checkpointer.save(fresh.model, *fresh.adam, {1, 100, 12.5}), req.out_dir / "checkpoint-1");
  for (const char* f : {"model.json", "weights.pt", "checkpoint.pt", "train_state.json"}) {
    EXPECT_TRUE(fs::exists(req.out_dir / "checkpoint-1" / f)) << f;
    EXPECT_TRUE(fs::equivalent(req.out_dir / f, req.out_dir / "checkpoint-1" / f)) << f;
  }
  EXPECT_TRUE(fs::exists(req.out_dir / "checkpoint.json"));

  req.resume = true;
  training::RunStart resumed = training::start_run(req, frames, quiet);
  EXPECT_TRUE(resumed.resumed);
  EXPECT_EQ(resumed.step, 1);
  EXPECT_EQ(resumed.elapsed_s, 12.5);  // a time budget's spent part goes on from the checkpoint's
  EXPECT_EQ(resumed.checkpoint_set, "checkpoint-1");
  const auto a = fresh.model.impl()->net->parameters(), b = resumed.model.impl()->net->parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(torch::equal(a[i], b[i])) << i;
  // The optimiser's state too: one more step from each gives the same weights.
  training::StepRunner runner2(*resumed.model.impl(), req.options, quiet);
  training::BatchLoader l1(frames, req.options, 7, fresh.model.config().centre, false);
  training::BatchLoader l2(frames, req.options, 7, resumed.model.config().centre, false);
  runner.step(l1.take(), *fresh.adam, 1e-3, split, [](double&) {});
  runner2.step(l2.take(), *resumed.adam, 1e-3, split, [](double&) {});
  const auto a2 = fresh.model.impl()->net->parameters(), b2 = resumed.model.impl()->net->parameters();
  for (size_t i = 0; i < a2.size(); ++i) EXPECT_TRUE(torch::equal(a2[i], b2[i])) << i;
  // Adam's state fits the network and has taken the train state's steps; another step or another width is
  // refused naming the file and the tensor.
  EXPECT_NO_THROW(training::check_optimizer_state(*resumed.adam, resumed.model.impl()->net, 2, "adam.pt"));
  const std::string step =
      test::error_of([&] { training::check_optimizer_state(*resumed.adam, resumed.model.impl()->net, 3, "adam.pt"); });
  EXPECT_NE(step.find("adam.pt: the optimiser state has taken 2 steps, train_state.json says step 3"),
            std::string::npos)
      << step;
  ModelConfig wider = resumed.model.config();
  wider.width = 0.5;
  Model other = Model::create(wider, "cpu");
  torch::optim::Adam other_adam(other.impl()->net->parameters(), torch::optim::AdamOptions(1e-3));
  std::ostringstream saved;
  torch::save(*resumed.adam, saved);
  std::istringstream in(saved.str());
  torch::load(other_adam, in);  // LibTorch takes it: the tensors are matched by position, not checked
  const std::string width =
      test::error_of([&] { training::check_optimizer_state(other_adam, other.impl()->net, 2, "adam.pt"); });
  EXPECT_NE(width.find("adam.pt: the optimiser state of tensor '"), std::string::npos) << width;
  EXPECT_NE(width.find("another network"), std::string::npos) << width;
  // A mismatched architecture is refused, naming the file.
  req.options.model.width = 0.5;
  EXPECT_NE(test::error_of([&] { training::start_run(req, frames, quiet); }).find("train_state.json"),
            std::string::npos);
}

}  // namespace scr
