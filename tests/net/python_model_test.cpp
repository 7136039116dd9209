// A saved model read from Python: scripts/scr_model.py loads weights.pt with torch.jit.load into its own
// CoordNet and predicts what scr::Model::predict predicts (needs python3-torch and python3-numpy; skipped
// without them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "common/test_support.h"
#include "data/npy.h"
#include "net/model.h"
#include "net/model_impl.h"

namespace scr {
namespace {

TEST(net, python_reads_a_saved_model_and_predicts_the_same) {
  const std::string python = test::python_with("torch, numpy");
  if (python.empty())
    GTEST_SKIP() << "python3 with torch and numpy not installed (scripts/install-deps.sh --tests installs them; "
                    "scripts/test.sh asks for it)";
  const fs::path script = fs::path(SCR_SOURCE_DIR) / "scripts" / "scr_model.py";
  struct Case {
    double width;
    bool batch_norm;
    int levels, w, h;
    const char* architecture;
  };
  // With BatchNorm (its statistics set away from 0 / 1 below) and without; all levels at a size that is no
  // multiple of 128 (the crops), a few levels at another; the local network (the cpu preset's).
  for (const Case& k : {Case{0.25, true, 4, 64, 48, "table1"}, Case{0.125, false, 7, 53, 37, "table1"},
                        Case{0.25, true, 4, 64, 48, "local"}}) {
    SCOPED_TRACE(std::string(k.architecture) + ", " + std::to_string(k.levels) + " levels, batch_norm " +
                 std::to_string(k.batch_norm));
    test::TempDir tmp;
    ModelConfig c;
    c.architecture = k.architecture;
    c.width = k.width;
    c.batch_norm = k.batch_norm;
    c.levels = k.levels;
    c.input_width = k.w;
    c.input_height = k.h;
    c.centre = Eigen::Vector3d(0.4, -1.1, 2.3);
    Model model = Model::create(c, "cpu", 11);
    {
      torch::NoGradGuard no_grad;
      torch::manual_seed(3);
      for (auto& b : model.impl()->net->named_buffers())
        if (b.key().find("running_mean") != std::string::npos)
          b.value().normal_(0, 0.3);
        else if (b.key().find("running_var") != std::string::npos)
          b.value().uniform_(0.5, 2.0);
      for (auto& p : model.impl()->net->named_parameters())
        if (p.key().rfind("bn", 0) == 0) p.value().uniform_(0.5, 1.5);  // BatchNorm's gamma and beta
    }
    model.save(tmp.path() / "model");
    cv::Mat color(k.h, k.w, CV_8UC3);
    cv::randu(color, cv::Scalar::all(0), cv::Scalar::all(256));
    cv::Mat as_float;
    color.convertTo(as_float, CV_32FC3);
    write_npy(tmp.path() / "in.npy", as_float);
    const cv::Mat want = Model::load(tmp.path() / "model", "cpu", "fp32").predict(color);
    const auto [rc, out] =
        test::run_capture(python + " " + script.string() + " " + (tmp.path() / "model").string() + " --input " +
                          (tmp.path() / "in.npy").string() + " --out " + (tmp.path() / "py.npy").string() + " 2>&1");
    ASSERT_EQ(rc, 0) << out;
    const cv::Mat got = read_npy(tmp.path() / "py.npy");
    ASSERT_EQ(got.size(), want.size());
    ASSERT_EQ(got.type(), want.type());
    cv::Mat diff;
    cv::absdiff(got, want, diff);
    double worst = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    // How much the prediction varies over the image (per axis, the largest): the comparison means little for
    // a network whose output hardly depends on its input.
    cv::Scalar mean, dev;
    cv::meanStdDev(want, mean, dev);
    const double spread = std::max({dev[0], dev[1], dev[2]});
    std::printf("Python vs C++: largest difference %.3g m; the prediction's spread %.3g m\n", worst, spread);
    EXPECT_LT(worst, 1e-4) << "metres";
    EXPECT_GT(spread, 100 * worst);
    // The tensor listing names every tensor of the C++ network.
    const auto [rc2, listing] =
        test::run_capture(python + " " + script.string() + " " + (tmp.path() / "model").string() + " 2>&1");
    ASSERT_EQ(rc2, 0) << listing;
    for (const auto& p : model.impl()->net->named_parameters())
      EXPECT_NE(listing.find(p.key() + " "), std::string::npos) << p.key();
  }
}

}  // namespace
}  // namespace scr
