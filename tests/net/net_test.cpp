// The networks and the loss (this test touches tensors, so it includes torch like engine/net does).
#include <gtest/gtest.h>

#include "common/test_support.h"
#include "core/error.h"
#include "net/coord_net.h"
#include "net/model.h"
#include "net/model_impl.h"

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
  std::printf("CoordNet width 1: %lld parameters, %.1f MB as float32\n", static_cast<long long>(n), n * 4.0 / (1 << 20));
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
  const double e0 = 50.0 * 2.0 * std::sin(std::atan2(0.1, 2.0) / 2.0), e1 = 100.0 * 2.0 * std::sin(std::atan2(0.2, 4.0) / 2.0);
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
