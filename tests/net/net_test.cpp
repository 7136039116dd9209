// The networks and the loss (this test touches tensors, so it includes torch like engine/net does).
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "core/cpu_features.h"
#include "core/error.h"
#include "core/json_io.h"
#include "net/coord_net.h"
#include "net/model.h"
#include "net/model_impl.h"

#include <tuple>

namespace scr {

TEST(net, output_matches_input_size_for_any_size) {
  torch::manual_seed(1);
  net::CoordNet model(0.125);
  model->eval();
  torch::NoGradGuard no_grad;
  for (auto [h, w] : std::vector<std::pair<int, int>>{{480, 640}, {120, 160}, {96, 128}, {37, 53}}) {
    torch::Tensor y = model->forward(torch::randn({2, 3, h, w}));
    ASSERT_EQ(y.sizes(), torch::IntArrayRef({2, 3, h, w})) << h << "x" << w;
  }
}

TEST(net, table1_layers_and_parameter_count) {
  net::CoordNet model(1.0);
  // Layer names and shapes of Table 1 (DispNetS layout): kernels 7,7,5,5,3...; 32..512 channels.
  auto params = model->named_parameters();
  EXPECT_EQ(params["conv1a.weight"].sizes(), torch::IntArrayRef({32, 3, 7, 7}));
  EXPECT_EQ(params["conv1b.weight"].sizes(), torch::IntArrayRef({32, 32, 7, 7}));
  EXPECT_EQ(params["conv2a.weight"].sizes(), torch::IntArrayRef({64, 32, 5, 5}));
  EXPECT_EQ(params["conv3a.weight"].sizes(), torch::IntArrayRef({128, 64, 3, 3}));
  EXPECT_EQ(params["conv7b.weight"].sizes(), torch::IntArrayRef({512, 512, 3, 3}));
  EXPECT_EQ(params["upconv6.weight"].sizes(), torch::IntArrayRef({512, 512, 3, 3}));  // transposed: in, out
  EXPECT_EQ(params["iconv6.weight"].sizes(), torch::IntArrayRef({512, 1024, 3, 3}));
  EXPECT_EQ(params["iconv1.weight"].sizes(), torch::IntArrayRef({32, 64, 3, 3}));
  EXPECT_EQ(params["iconv0.weight"].sizes(), torch::IntArrayRef({16, 16, 3, 3}));
  EXPECT_EQ(params["coord_pred.weight"].sizes(), torch::IntArrayRef({3, 16, 3, 3}));
  int64_t n = net::parameter_count(*model);
  std::printf("CoordNet width 1: %lld parameters, %.1f MB as float32\n", static_cast<long long>(n),
              n * 4.0 / (1 << 20));
  EXPECT_GT(n * 4.0 / (1 << 20), 100);  // the paper's model is about 120 MB
  EXPECT_LT(n * 4.0 / (1 << 20), 140);
  // Strides: conv{i}a halves, upconv doubles.
  torch::NoGradGuard no_grad;
  EXPECT_EQ(net::CoordNet(0.125)->forward(torch::randn({1, 3, 128, 128})).size(2), 128);
}

TEST(net, loss_ignores_invalid_pixels) {
  torch::Tensor pred = torch::zeros({1, 3, 4, 4}, torch::requires_grad());
  torch::Tensor target = torch::zeros({1, 3, 4, 4});
  torch::Tensor mask = torch::zeros({1, 1, 4, 4});
  target.index_put_({0, 0, 1, 2}, 3.0);  // valid pixel, 3 m off
  target.index_put_({0, 1, 1, 2}, 4.0);  // -> distance 5
  mask.index_put_({0, 0, 1, 2}, 1.0);
  target.index_put_({0, 0, 3, 3}, 100.0);  // invalid pixel with a huge error
  torch::Tensor loss = net::masked_euclidean_loss(pred, target, mask);
  EXPECT_NEAR(loss.item<double>(), 5.0, 1e-5);
  loss.backward();
  torch::Tensor g = pred.grad();
  EXPECT_EQ(g.index({0, 0, 3, 3}).item<float>(), 0.0f);  // no gradient from the invalid pixel
  EXPECT_NEAR(g.index({0, 0, 1, 2}).item<float>(), -0.6f, 1e-5);
  EXPECT_NEAR(g.index({0, 1, 1, 2}).item<float>(), -0.8f, 1e-5);
  EXPECT_EQ(g.abs().sum().item<float>(), g.index({0, torch::indexing::Slice(), 1, 2}).abs().sum().item<float>());
}

TEST(net, ray_angle_loss_weighs_errors_across_the_ray_in_pixels) {
  // Camera centre (1, 0, 0); the true point 2 m in front of it along +z, at pixel (0, 0) of a 2 x 2 image.
  const torch::Tensor centres = torch::tensor({{1.0f, 0.0f, 0.0f}});
  const torch::Tensor focal = torch::tensor({50.0f});
  torch::Tensor target = torch::zeros({1, 3, 2, 2});
  torch::Tensor mask = torch::zeros({1, 1, 2, 2});
  target.index_put_({0, 0, 0, 0}, 1.0);
  target.index_put_({0, 2, 0, 0}, 2.0);
  mask.index_put_({0, 0, 0, 0}, 1.0);
  target.index_put_({0, 0, 1, 1}, 7.0);  // an invalid pixel, far from the prediction below
  auto loss_at = [&](float dx, float dz, torch::Tensor* grad = nullptr) {
    torch::Tensor pred = target.clone();
    pred.index_put_({0, 0, 0, 0}, 1.0f + dx);
    pred.index_put_({0, 2, 0, 0}, 2.0f + dz);
    pred.index_put_({0, 0, 1, 1}, -3.0f);
    pred.requires_grad_(true);
    torch::Tensor loss = net::masked_ray_angle_loss(pred, target, mask, centres, focal);
    if (grad) {
      loss.backward();
      *grad = pred.grad();
    }
    return loss.item<double>();
  };
  // Along the ray: no cost (the solver cannot see it either). Across: the chord of the angle times the focal
  // length, about f * dx / z pixels.
  EXPECT_NEAR(loss_at(0.0f, 0.5f), 0.0, 1e-3);
  const double angle = std::atan2(0.1, 2.0);
  EXPECT_NEAR(loss_at(0.1f, 0.0f), 50.0 * 2.0 * std::sin(angle / 2.0), 1e-3);
  // The same lateral offset nearer the camera is a wider angle (the reprojection error grows as 1 / depth).
  torch::Tensor g;
  loss_at(0.1f, -1.0f, &g);
  EXPECT_GT(loss_at(0.1f, -1.0f), 1.9 * loss_at(0.1f, 0.0f));
  EXPECT_EQ(g.index({0, torch::indexing::Slice(), 1, 1}).abs().sum().item<float>(), 0.0f);  // invalid: no gradient
  EXPECT_GT(g.index({0, 0, 0, 0}).item<float>(), 0.0f);  // pulls x back towards the ray

  // Two samples with their own centres and focal lengths: each pixel is measured from its own sample's.
  // Sample 1's camera sits at the origin, its true point 4 m along +z; its prediction is 0.2 m off in y.
  torch::Tensor t2 = torch::zeros({2, 3, 2, 2}), m2 = torch::zeros({2, 1, 2, 2});
  t2.index_put_({0}, target[0]);
  m2.index_put_({0}, mask[0]);
  t2.index_put_({1, 2, 0, 1}, 4.0);
  m2.index_put_({1, 0, 0, 1}, 1.0);
  torch::Tensor p2 = t2.clone();
  p2.index_put_({0, 0, 0, 0}, 1.1f);  // sample 0: 0.1 m across at 2 m, as above
  p2.index_put_({1, 1, 0, 1}, 0.2f);
  const torch::Tensor c2 = torch::tensor({{1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}});
  const torch::Tensor f2 = torch::tensor({50.0f, 100.0f});
  const double e0 = 50.0 * 2.0 * std::sin(std::atan2(0.1, 2.0) / 2.0),
               e1 = 100.0 * 2.0 * std::sin(std::atan2(0.2, 4.0) / 2.0);
  EXPECT_NEAR(net::masked_ray_angle_loss(p2, t2, m2, c2, f2).item<double>(), (e0 + e1) / 2.0, 1e-3);
}

TEST(net, model_save_load_round_trip_and_bad_folders) {
  test::TempDir dir;
  ModelConfig c;
  c.width = 0.125;
  c.input_width = 64;
  c.input_height = 48;
  c.centre = Eigen::Vector3d(1, 2, 3);
  Model m = Model::create(c, "cpu", 3);
  m.save(dir.path() / "m");
  Model back = Model::load(dir.path() / "m", "cpu");
  EXPECT_EQ(back.config().input_width, 64);
  EXPECT_DOUBLE_EQ(back.config().centre.y(), 2);
  cv::Mat color(48, 64, CV_8UC3, cv::Scalar(10, 200, 30));
  cv::Mat a = m.predict(color), b = back.predict(color);
  EXPECT_EQ(a.type(), CV_32FC3);
  EXPECT_LT(cv::norm(a, b, cv::NORM_INF), 1e-6);
  // A different image size is resized to the input size.
  EXPECT_EQ(m.predict(cv::Mat(96, 128, CV_8UC3, cv::Scalar(1, 2, 3))).cols, 64);
  // Corrupt weights, weights of another width, a missing folder: errors that name the file.
  write_file_atomic(dir.path() / "m" / "weights.pt", std::string("garbage"));
  try {
    Model::load(dir.path() / "m", "cpu");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("weights.pt"), std::string::npos) << e.what();
  }
  ModelConfig wide = c;
  wide.width = 0.25;
  Model::create(wide, "cpu").save(dir.path() / "w");
  fs::copy_file(dir.path() / "w" / "weights.pt", dir.path() / "m" / "weights.pt", fs::copy_options::overwrite_existing);
  EXPECT_THROW(Model::load(dir.path() / "m", "cpu"), Error);
  EXPECT_THROW(Model::load(dir.path() / "nope", "cpu"), Error);
}

// model.json that contradicts its weights (issue 18, item 8): BatchNorm weights under "batch_norm": false, or
// the deeper levels' weights under a smaller "levels", are refused naming weights.pt and the first tensor
// without a place; before, Module::load ignored what it did not ask for and the model predicted something else.
TEST(net, weights_with_tensors_the_architecture_lacks_are_refused) {
  test::TempDir dir;
  ModelConfig c;
  c.width = 0.125;
  c.input_width = 64;
  c.input_height = 48;
  auto load_error = [&](const ModelConfig& saved, const ModelConfig& claimed) {
    const fs::path m = dir.path() / "m";
    fs::remove_all(m);
    Model::create(saved, "cpu", 3).save(m);
    Json j = load_json_file(m / "model.json");
    j["model"] = claimed.to_json();
    save_json_file(m / "model.json", j);
    return test::error_of([&] { Model::load(m, "cpu"); });
  };
  ModelConfig with_bn = c, plain = c;
  with_bn.batch_norm = true;
  std::string err = load_error(with_bn, plain);
  EXPECT_NE(err.find("weights.pt"), std::string::npos) << err;
  EXPECT_NE(err.find("'bn1a'"), std::string::npos) << err;
  EXPECT_NE(err.find("batch_norm false"), std::string::npos) << err;
  ModelConfig deep = c, shallow = c;
  shallow.levels = 5;
  err = load_error(deep, shallow);
  EXPECT_NE(err.find("'conv6a'"), std::string::npos) << err;
  EXPECT_NE(err.find("levels 5"), std::string::npos) << err;
  // The other way round (the file lacks tensors the architecture has) was already refused; and a model whose
  // model.json tells the truth loads.
  EXPECT_NE(load_error(plain, with_bn).find("weights.pt"), std::string::npos);
  EXPECT_EQ(load_error(with_bn, with_bn), "");
}

// An input size inside the per-side range but far above any camera's (4096x4096 ran for minutes and 2.4 GB)
// is refused where model.json is read, naming the file, and by the training options.
TEST(net, inputs_above_the_pixel_bound_are_refused) {
  test::TempDir dir;
  Json j = {{"model", ModelConfig{}.to_json()}};
  j["model"]["input_width"] = 4096;
  j["model"]["input_height"] = 4096;
  save_json_file(dir.path() / "model.json", j);
  std::string err = test::error_of([&] { Model::load(dir.path(), "cpu"); });
  EXPECT_NE(err.find("model.json"), std::string::npos) << err;
  EXPECT_NE(err.find("input_width"), std::string::npos) << err;
  j["model"]["input_width"] = 2048;
  j["model"]["input_height"] = 2048;  // each side in range, the pixels not
  save_json_file(dir.path() / "model.json", j);
  err = test::error_of([&] { Model::load(dir.path(), "cpu"); });
  EXPECT_NE(err.find("pixels"), std::string::npos) << err;
  ModelConfig largest;
  largest.input_width = 2048;
  largest.input_height = 1536;
  EXPECT_NO_THROW(largest.check());
}

TEST(net, tensor_conversion_keeps_values_and_masks_nan) {
  cv::Mat coords(2, 3, CV_32FC3, cv::Scalar(1.5f, -2.0f, 3.0f));
  coords.at<cv::Vec3f>(1, 2) = cv::Vec3f(NAN, NAN, NAN);
  torch::Tensor target, mask;
  net::coords_to_tensor({coords}, Eigen::Vector3d(0.5, 0, 1), target, mask);
  EXPECT_FLOAT_EQ(target.index({0, 0, 0, 1}).item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(target.index({0, 2, 0, 1}).item<float>(), 2.0f);
  EXPECT_EQ(mask.index({0, 0, 1, 2}).item<float>(), 0.0f);
  EXPECT_EQ(target.index({0, 0, 1, 2}).item<float>(), 0.0f);
  cv::Mat back = net::tensor_to_coords(target, 0, Eigen::Vector3d(0.5, 0, 1));
  EXPECT_FLOAT_EQ(back.at<cv::Vec3f>(0, 0)[0], 1.5f);
}

}  // namespace scr

namespace scr {

// The precision choice with an injected CPU: auto follows the CPU's bf16 flags, an explicit bf16 without
// them is an error naming them, fp32 is always fp32, cuda's auto is fp32.
TEST(net, precision_auto_follows_the_cpu_and_bf16_without_support_is_an_error) {
  CpuFeatures none;
  none.known = true;
  CpuFeatures avx = none, amx = none;
  avx.avx512_bf16 = true;
  amx.amx_bf16 = true;
  EXPECT_EQ(resolve_precision("auto", "cpu", none), "fp32");
  EXPECT_EQ(resolve_precision("auto", "cpu", avx), "bf16");
  EXPECT_EQ(resolve_precision("auto", "cpu", amx), "bf16");
  EXPECT_EQ(resolve_precision("fp32", "cpu", avx), "fp32");
  EXPECT_EQ(resolve_precision("bf16", "cpu", amx), "bf16");
  EXPECT_EQ(resolve_precision("auto", "cuda", none), "fp32");
  EXPECT_EQ(resolve_precision("bf16", "cuda", none), "bf16");
  try {
    resolve_precision("bf16", "cpu", none);
    FAIL() << "bf16 on a CPU without bf16 support was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("avx512_bf16"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("amx_bf16"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolve_precision("fp16", "cpu", avx), Error);
  EXPECT_NE(describe_precision("auto", "fp32", none).find("no bf16 support"), std::string::npos);
}

// The same weights in fp32 and in bf16 (autocast) predict nearly the same coordinates. Tolerance: bf16 keeps
// 8 significant bits (relative rounding 2^-9 per value) through 20 layers; measured here (width 0.25, 64x48)
// at 0.1-0.2 % of the output's standard deviation at the median pixel and 0.4-1.2 % at the worst, so the
// bounds are 1 % (median) and 5 % (worst pixel) of it. The output layer runs in float32, so the result is float32 in
// both. Only where the CPU has bf16 (elsewhere the program never runs it: auto is fp32 and an explicit bf16 is refused;
// oneDNN's emulation there rounds differently: measured on an AVX2-only EPYC at 6.2 % worst).
TEST(net, bf16_forward_agrees_with_fp32_on_the_same_weights) {
  if (!cpu_features().bf16()) GTEST_SKIP() << "this CPU reports no bf16 support (" << cpu_features().describe() << ")";
  torch::manual_seed(4);
  for (bool batch_norm : {false, true}) {
    net::CoordNet model(0.25, batch_norm);
    model->eval();
    torch::NoGradGuard no_grad;
    torch::Tensor x = torch::randn({2, 3, 48, 64});
    torch::Tensor y32 = model->forward(x), y16;
    {
      net::AutocastScope autocast(torch::Device(torch::kCPU), true);
      y16 = model->forward(x);
    }
    ASSERT_EQ(y16.scalar_type(), torch::kFloat32);
    const double spread = y32.std().item<double>();
    torch::Tensor diff = (y16 - y32).abs();
    const double med = diff.median().item<double>(), worst = diff.max().item<double>();
    std::printf("bf16 vs fp32 (batch_norm %d): output std %.4f, |diff| median %.5f (%.2f %%), max %.5f (%.2f %%)\n",
                batch_norm, spread, med, 100 * med / spread, worst, 100 * worst / spread);
    EXPECT_GT(med, 0.0);  // bf16 did run (the same value everywhere would mean autocast was off)
    EXPECT_LT(med, 0.01 * spread);
    EXPECT_LT(worst, 0.05 * spread);
    // Outside the scope autocast is off again: fp32 to the bit.
    EXPECT_TRUE(torch::equal(model->forward(x), y32));
  }
}

// The weight gradients of one bf16 training step agree with fp32's, layer by layer, at 64x48 (where the
// deepest layers are 1x1: oneDNN 2.6 gets a stride-2 bf16 convolution on a one-pixel-wide input wrong, and
// CoordNet runs that one in float32). Without BatchNorm (which makes a bias's exact gradient 0, so rounding
// is all that is left of it). Bound: 5 % of each layer's fp32 gradient norm (measured: the worst about 1.2 %).
// Skipped where the CPU has no bf16, as above (emulated there: 5.2 % worst, measured).
TEST(net, bf16_gradients_agree_with_fp32_at_small_inputs) {
  if (!cpu_features().bf16()) GTEST_SKIP() << "this CPU reports no bf16 support (" << cpu_features().describe() << ")";
  for (int levels : {7, 5}) {
    torch::manual_seed(6);
    net::CoordNet model(0.25, false, levels);
    model->train();
    torch::Tensor x = torch::randn({4, 3, 48, 64}), target = torch::randn({4, 3, 48, 64}),
                  mask = torch::ones({4, 1, 48, 64});
    auto grads = [&](bool bf16) {
      for (auto& p : model->parameters()) p.mutable_grad() = torch::Tensor();
      torch::Tensor pred;
      {
        net::AutocastScope autocast(torch::Device(torch::kCPU), bf16);
        pred = model->forward(x);
      }
      net::masked_euclidean_loss(pred, target, mask).backward();
      std::vector<torch::Tensor> g;
      for (auto& p : model->parameters()) g.push_back(p.grad().clone());
      return g;
    };
    const auto g32 = grads(false), g16 = grads(true);
    const auto names = model->named_parameters().keys();
    double worst = 0;
    std::string worst_name;
    for (size_t i = 0; i < g32.size(); ++i) {
      const double scale = g32[i].norm().item<double>();
      if (scale == 0) continue;
      const double err = (g16[i] - g32[i]).norm().item<double>() / scale;
      ASSERT_TRUE(std::isfinite(err)) << names[i];
      EXPECT_LT(err, 0.05) << names[i] << " (levels " << levels << ")";
      if (err > worst) worst = err, worst_name = names[i];
    }
    std::printf("levels %d: bf16 vs fp32 weight gradients, worst layer %s at %.2f %% of its norm\n", levels,
                worst_name.c_str(), 100 * worst);
  }
}

// Channels-last weights and inputs give the same values as contiguous ones.
TEST(net, channels_last_keeps_the_values) {
  torch::manual_seed(5);
  net::CoordNet model(0.25, true);
  model->eval();
  torch::NoGradGuard no_grad;
  torch::Tensor x = torch::randn({2, 3, 48, 64});
  torch::Tensor a = model->forward(x);
  net::set_channels_last(*model, true);
  EXPECT_TRUE(model->named_parameters()["conv2a.weight"].is_contiguous(torch::MemoryFormat::ChannelsLast));
  torch::Tensor b = model->forward(x.contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_LT((a - b).abs().max().item<double>(), 1e-4 * a.abs().max().item<double>());
}

// The forward's multiply-adds (scr bench net's GFLOP/s), checked against a count from the weights' names:
// level l runs at ceil(H / 2^l) x ceil(W / 2^l) (halving with rounding up, l times), conv{l}a/b at level l,
// upconv{k} on level k + 1's pixels (a transposed layer's weights meet each input pixel once), iconv{k} at
// level k (the upconv output cropped to it), coord_pred at the input's. Sizes that no level divides check
// the rounding and the crops.
TEST(net, forward_multiply_adds_are_each_layers_weights_times_its_pixels) {
  for (const auto& [width, levels, height_px, width_px] : std::vector<std::tuple<double, int, int64_t, int64_t>>{
           {1.0, 7, 480, 640}, {1.0, 7, 256, 384}, {0.5, 4, 48, 64}, {0.25, 5, 37, 53}, {0.25, 7, 37, 53}}) {
    const int64_t h = height_px, w = width_px;
    net::CoordNet model(width, true, levels);
    auto pixels = [h, w](int level) {
      const int64_t d = int64_t{1} << level;
      return ((h + d - 1) / d) * ((w + d - 1) / d);
    };
    int64_t expected = 0;
    for (const auto& p : model->named_parameters()) {
      const std::string& name = p.key();
      if (name.size() < 7 || name.compare(name.size() - 7, 7, ".weight") != 0 || p.value().dim() != 4) continue;
      const size_t digit = name.find_first_of("0123456789");
      const int level = digit == std::string::npos ? 0 : name[digit] - '0';
      const bool upconv = name.rfind("upconv", 0) == 0;
      ASSERT_TRUE(upconv || name.rfind("conv", 0) == 0 || name.rfind("iconv", 0) == 0 ||
                  name.rfind("coord_pred", 0) == 0)
          << "a 4-D weight of no known layer: " << name;
      expected += p.value().numel() * pixels(upconv ? level + 1 : level);  // upconv{k} reads level k + 1
    }
    EXPECT_EQ(model->forward_macs(h, w), expected) << width << " " << levels << " " << h << "x" << w;
  }
  std::printf("CoordNet width 1 at 640x480: %.2f G multiply-adds a forward\n",
              net::CoordNet(1.0)->forward_macs(480, 640) / 1e9);
}

// Fewer levels leave the deepest layers out, keep Table 1's names and sizes for the rest and any input size.
TEST(net, fewer_levels_leave_the_deepest_layers_out) {
  net::CoordNet full(0.5, true), five(0.5, true, 5);
  auto params = five->named_parameters();
  EXPECT_EQ(five->levels(), 5);
  EXPECT_TRUE(params.contains("conv5b.weight"));
  EXPECT_FALSE(params.contains("conv6a.weight"));
  EXPECT_FALSE(params.contains("upconv5.weight"));
  EXPECT_EQ(params["upconv4.weight"].sizes(), torch::IntArrayRef({256, 128, 3, 3}));  // conv5b's 256 -> 128
  EXPECT_EQ(params["iconv4.weight"].sizes(), full->named_parameters()["iconv4.weight"].sizes());
  std::printf("width 0.5: %lld parameters with 7 levels, %lld with 5\n",
              static_cast<long long>(net::parameter_count(*full)), static_cast<long long>(net::parameter_count(*five)));
  EXPECT_LT(net::parameter_count(*five), net::parameter_count(*full) / 2);
  five->eval();
  torch::NoGradGuard no_grad;
  for (auto [h, w] : std::vector<std::pair<int, int>>{{48, 64}, {37, 53}})
    EXPECT_EQ(five->forward(torch::randn({1, 3, h, w})).sizes(), torch::IntArrayRef({1, 3, h, w}));
  // model.json: levels round-trip; a file without the key (older models) is Table 1.
  ModelConfig c;
  c.levels = 5;
  EXPECT_EQ(ModelConfig::from_json(c.to_json(), "test").levels, 5);
  Json old = c.to_json();
  old.erase("levels");
  EXPECT_EQ(ModelConfig::from_json(old, "test").levels, 7);
  c.levels = 0;
  EXPECT_THROW(c.check(), Error);
}

// The soft-clamped loss: eq. 1 below the clamp, sqrt(clamp * d) above it, and a gradient that fades there.
TEST(net, soft_clamped_loss_pulls_less_on_gross_errors) {
  torch::Tensor target = torch::zeros({1, 3, 1, 2});
  target.index_put_({0, 0, 0, 0}, 0.1);  // 0.1 m off: under a 0.5 m clamp
  target.index_put_({0, 0, 0, 1}, 2.0);  // 2 m off: over it
  torch::Tensor mask = torch::ones({1, 1, 1, 2});
  torch::Tensor pred = torch::zeros({1, 3, 1, 2}, torch::requires_grad());
  torch::Tensor loss = net::masked_soft_clamped_loss(pred, target, mask, 0.5);
  EXPECT_NEAR(loss.item<double>(), (0.1 + std::sqrt(0.5 * 2.0)) / 2, 1e-5);
  loss.backward();
  // d/dpred of d is -1/2 (mean of 2) along x; of sqrt(c d) it is -0.5 sqrt(c / d) / 2 = -0.125.
  EXPECT_NEAR(pred.grad().index({0, 0, 0, 0}).item<float>(), -0.5f, 1e-4);
  EXPECT_NEAR(pred.grad().index({0, 0, 0, 1}).item<float>(), -0.125f, 1e-4);
  // clamp 0 is eq. 1 itself.
  EXPECT_NEAR(net::masked_soft_clamped_loss(pred, target, mask, 0).item<double>(),
              net::masked_euclidean_loss(pred, target, mask).item<double>(), 1e-7);
}

}  // namespace scr

namespace scr {

net::CoordNet local_net(double width, bool batch_norm) {
  ModelConfig c;
  c.architecture = kLocal;
  c.width = width;
  c.batch_norm = batch_norm;
  return net::CoordNet(c);
}

// The local network: one output per 8 x 8 input pixels, named layers, and the head on pixels (the head phase)
// is the network's own head.
TEST(net, local_network_predicts_at_stride_8_and_its_head_runs_on_pixels) {
  torch::manual_seed(2);
  net::CoordNet model = local_net(0.5, true);
  EXPECT_TRUE(model->local());
  EXPECT_EQ(model->output_stride(), 8);
  auto params = model->named_parameters();
  EXPECT_EQ(params["conv1.weight"].sizes(), torch::IntArrayRef({32, 48, 3, 3}));  // 4 x 4 blocks of RGB: 48
  EXPECT_EQ(params["conv3.weight"].sizes(), torch::IntArrayRef({64, 32, 3, 3}));
  EXPECT_EQ(params["head2.weight"].sizes(), torch::IntArrayRef({128, 128, 1, 1}));
  EXPECT_EQ(params["coord_pred.weight"].sizes(), torch::IntArrayRef({3, 128, 1, 1}));
  EXPECT_FALSE(params.contains("conv1a.weight"));
  model->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, 3, 48, 64});
  const torch::Tensor y = model->forward(x);
  ASSERT_EQ(y.sizes(), torch::IntArrayRef({2, 3, 6, 8}));
  const torch::Tensor f = model->encode(x);
  ASSERT_EQ(f.sizes(), torch::IntArrayRef({2, model->feature_channels(), 6, 8}));
  const torch::Tensor pixels = f.permute({0, 2, 3, 1}).reshape({-1, f.size(1)});
  const torch::Tensor from_head = model->head(pixels).view({2, 6, 8, 3}).permute({0, 3, 1, 2});
  EXPECT_LT((from_head - y).abs().max().item<double>(), 1e-5);
  EXPECT_EQ(model->head_parameters().size(), 6u);  // head1, head2, coord_pred: weight and bias each
  EXPECT_THROW(model->forward(torch::randn({1, 3, 44, 64})), c10::Error);  // sides must be multiples of 8
  // model.json: the architecture round-trips; a file without the key is Table 1; a bad one is an error.
  ModelConfig c;
  c.architecture = kLocal;
  c.input_width = 256;
  c.input_height = 192;
  EXPECT_EQ(ModelConfig::from_json(c.to_json(), "m").architecture, "local");
  EXPECT_EQ(c.output_width(), 32);
  EXPECT_EQ(c.output_height(), 24);
  Json old = c.to_json();
  old.erase("architecture");
  EXPECT_EQ(ModelConfig::from_json(old, "m").architecture, "table1");
  c.input_width = 250;  // not a multiple of the stride
  EXPECT_THROW(c.check(), Error);
  c.input_width = 256;
  c.architecture = "dispnet";
  EXPECT_THROW(c.check(), Error);
}

// Its receptive field: an output depends on the input pixels within receptive_field_px() of it and on no other
// (a change just outside moves nothing; one at its edge does), so the stated 60 px is the network's own.
TEST(net, local_network_sees_exactly_its_receptive_field) {
  torch::manual_seed(3);
  net::CoordNet model = local_net(0.25, false);
  const int rf = model->receptive_field_px();
  EXPECT_EQ(rf, 60);
  model->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({1, 3, 128, 128});
  const torch::Tensor y = model->forward(x);
  // Output (8, 8): its block starts at input pixel 64. Find which input columns along row 67 move it.
  int lo = 1000, hi = -1;
  for (int u = 0; u < 128; ++u) {
    torch::Tensor x2 = x.clone();
    x2.index_put_({0, torch::indexing::Slice(), 67, u}, 10.0);
    if ((model->forward(x2)[0].index({torch::indexing::Slice(), 8, 8}) - y[0].index({torch::indexing::Slice(), 8, 8}))
            .abs()
            .max()
            .item<double>() > 0) {
      lo = std::min(lo, u);
      hi = std::max(hi, u);
    }
  }
  std::printf("local network: output (8, 8) depends on input columns %d-%d (%d px; receptive_field_px %d)\n", lo, hi,
              hi - lo + 1, rf);
  EXPECT_EQ(hi - lo + 1, rf);
  // Table 1 at the cpu-table1 preset's input: every output sees the whole 64x48 image and more.
  EXPECT_GT(net::CoordNet(0.5, true, 4)->receptive_field_px(), 64);
}

TEST(net, local_network_multiply_adds_are_its_layers_weights_times_their_pixels) {
  net::CoordNet model = local_net(1.0, true);
  const int64_t h = 192, w = 256, quarter = (h / 4) * (w / 4), eighth = (h / 8) * (w / 8);
  int64_t expected = 0;
  for (const auto& p : model->named_parameters()) {
    const std::string& name = p.key();
    if (p.value().dim() != 4) continue;
    const bool at_quarter = name.rfind("conv1.", 0) == 0 || name.rfind("conv2.", 0) == 0;
    expected += p.value().numel() * (at_quarter ? quarter : eighth);
  }
  EXPECT_EQ(model->forward_macs(h, w), expected);
  std::printf("local network width 1 at 256x192: %.3f G multiply-adds a forward\n", expected / 1e9);
}

}  // namespace scr
