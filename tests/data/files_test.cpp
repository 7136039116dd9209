// Parsing of pose and split files, image and .npy I/O.
#include <gtest/gtest.h>

#include <cmath>

#include "common/test_support.h"
#include "core/error.h"
#include "core/rng.h"
#include "data/frame.h"
#include "data/image_io.h"
#include "data/npy.h"
#include "data/seven_scenes_files.h"

namespace scr {
namespace {

using test::error_of;

}  // namespace

TEST(data, pose_parses_tabs_and_crlf) {
  // A real 7-Scenes pose (redkitchen seq-01 frame 150): tab-separated, CRLF, slightly non-orthonormal.
  std::string text =
      "  7.0352107e-001\t  3.1905547e-001\t -6.3492483e-001\t -9.1287065e-001\t\r\n"
      " -3.7097296e-001\t  9.2696339e-001\t  5.4754097e-002\t -3.4388667e-001\t\r\n"
      "  6.0605687e-001\t  1.9703214e-001\t  7.7053267e-001\t  7.5986093e-001\t\r\n"
      "  0.0000000e+000\t  0.0000000e+000\t  0.0000000e+000\t  1.0000000e+000\t\r\n";
  Rigid3 pose = parse_pose_text(text, "frame.pose.txt");
  EXPECT_LT(orthonormality_error(pose.rotation), 1e-12);  // projected to the nearest rotation
  EXPECT_NEAR(pose.rotation(0, 0), 0.70352107, 1e-3);
  // The inverse keeps the raw matrix inverse's translation (as DSLAM's pseudo ground truth has it); the camera
  // centre moves from the file's by |t| times the rotation's distance from a rotation.
  Eigen::Matrix4d raw;
  raw << 7.0352107e-001, 3.1905547e-001, -6.3492483e-001, -9.1287065e-001, -3.7097296e-001, 9.2696339e-001,
      5.4754097e-002, -3.4388667e-001, 6.0605687e-001, 1.9703214e-001, 7.7053267e-001, 7.5986093e-001, 0, 0, 0, 1;
  const Eigen::Vector3d raw_inverse_t = raw.inverse().topRightCorner<3, 1>();
  EXPECT_LT((pose.inverse().translation - raw_inverse_t).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d file_t = raw.topRightCorner<3, 1>();
  EXPECT_GT((pose.translation - file_t).norm(), 1e-6);  // this file's rotation is ~2e-4 off a rotation
  EXPECT_LT((pose.translation - file_t).norm(), 1e-3);
  // Spaces and LF give the same.
  std::string spaces = text;
  for (char& c : spaces) c = (c == '\t') ? ' ' : c;
  spaces.erase(std::remove(spaces.begin(), spaces.end(), '\r'), spaces.end());
  EXPECT_LT((parse_pose_text(spaces, "p").matrix() - pose.matrix()).norm(), 1e-15);
}

TEST(data, pose_rejects_bad_files_with_the_file_name) {
  std::string ident = "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  EXPECT_NO_THROW(parse_pose_text(ident, "a.pose.txt"));
  EXPECT_NE(error_of([] { parse_pose_text("1 0 0 0\n0 1 0 0\n0 0 1", "t.pose.txt"); }).find("t.pose.txt"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_pose_text("1 0 0 0\n0 1 0 0\n0 0 1 0\n", "t.pose.txt"); }).find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_pose_text("1 0 0 nan\n0 1 0 0\n0 0 1 0\n0 0 0 1", "n.pose.txt"); }).find("not finite"),
            std::string::npos);
  EXPECT_NE(error_of([] { parse_pose_text("1 0 0 x\n0 1 0 0\n0 0 1 0\n0 0 0 1", "x.pose.txt"); }).find("not a number"),
            std::string::npos);
  EXPECT_FALSE(error_of([] { parse_pose_text("1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 1 1", "r.pose.txt"); }).empty());
  // 2e-4 off orthonormal (as the dataset's own) is accepted; 1e-2 is rejected.
  EXPECT_NO_THROW(parse_pose_text("1.0002 0 0 0\n0 0.9998 0 0\n0 0 1 0\n0 0 0 1", "ok.pose.txt"));
  std::string far = error_of([] { parse_pose_text("1.01 0 0 0\n0 0.99 0 0\n0 0 1 0\n0 0 0 1", "far.pose.txt"); });
  EXPECT_NE(far.find("far.pose.txt"), std::string::npos);
  EXPECT_NE(far.find("not a rotation"), std::string::npos);
  // A reflection is not a rotation either.
  EXPECT_FALSE(error_of([] { parse_pose_text("-1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1", "m.pose.txt"); }).empty());
}

TEST(data, pose_file_round_trip) {
  test::TempDir dir;
  Rigid3 p(rotation_from_axis_angle(Eigen::Vector3d(0.3, -0.2, 1.0)), Eigen::Vector3d(0.1, -2.0, 3.3));
  write_pose_file(dir.path() / "p.pose.txt", p);
  Rigid3 q = read_pose_file(dir.path() / "p.pose.txt");
  EXPECT_LT((p.matrix() - q.matrix()).norm(), 1e-14);
}

TEST(data, split_file_accepts_crlf_comments_blank_lines) {
  auto seqs = parse_split_text("# training\r\nsequence1\r\n\r\n  sequence12  # twelfth\r\nsequence3", "TrainSplit.txt");
  ASSERT_EQ(seqs.size(), 3u);
  EXPECT_EQ(seqs[0], "seq-01");
  EXPECT_EQ(seqs[1], "seq-12");
  EXPECT_EQ(seqs[2], "seq-03");
}

TEST(data, split_file_errors) {
  EXPECT_NE(error_of([] { parse_split_text("# nothing\n\n", "TestSplit.txt"); }).find("empty split"),
            std::string::npos);
  std::string e = error_of([] { parse_split_text("sequence1\nseq2\n", "TestSplit.txt"); });
  EXPECT_NE(e.find("TestSplit.txt:2"), std::string::npos);
  EXPECT_NE(e.find("seq2"), std::string::npos);
  EXPECT_FALSE(error_of([] { parse_split_text("sequence0\n", "s"); }).empty());
}

TEST(data, frame_id_parse_and_name) {
  FrameId id = FrameId::parse("seq-01/frame-000150");
  EXPECT_EQ(id.sequence, "seq-01");
  EXPECT_EQ(id.number, 150);
  EXPECT_EQ(id.name(), "seq-01/frame-000150");
  EXPECT_EQ(FrameId::parse("seq-02/frame-000007.color.png").number, 7);
  EXPECT_EQ(FrameId::parse("3/42").name(), "seq-03/frame-000042");
  EXPECT_THROW(FrameId::parse("frame-000150"), Error);
}

TEST(data, png_round_trip_8_and_16_bit) {
  test::TempDir dir;
  Rng rng(3);
  cv::Mat color(37, 53, CV_8UC3), depth(37, 53, CV_16UC1);
  for (int i = 0; i < color.rows * color.cols * 3; ++i) color.data[i] = static_cast<uint8_t>(rng.below(256));
  for (int i = 0; i < depth.rows * depth.cols; ++i) depth.ptr<uint16_t>()[i] = static_cast<uint16_t>(rng.below(65536));
  write_png(dir.path() / "c.png", color);
  write_png(dir.path() / "d.png", depth);
  cv::Mat c2 = read_color_image(dir.path() / "c.png"), d2 = read_depth_image(dir.path() / "d.png");
  EXPECT_EQ(cv::norm(color, c2, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(depth, d2, cv::NORM_INF), 0);
  // An 8-bit file is not a depth image.
  std::string e = error_of([&] { read_depth_image(dir.path() / "c.png"); });
  EXPECT_NE(e.find("16-bit"), std::string::npos);
}

TEST(data, png_every_level_is_exact_for_every_type) {
  // 16-bit depth must come back bit for bit at every level (the edges 0, 255, 256, 65534, 65535 included), and
  // so must 8-bit grey / RGB / RGBA (read back as RGB: grey is replicated, alpha dropped).
  Rng rng(11);
  cv::Mat depth(31, 47, CV_16UC1), color(31, 47, CV_8UC3), grey(31, 47, CV_8UC1), rgba(31, 47, CV_8UC4);
  for (int i = 0; i < static_cast<int>(depth.total()); ++i)
    depth.ptr<uint16_t>()[i] = static_cast<uint16_t>(rng.below(65536));
  const uint16_t edges[] = {0, 1, 255, 256, 65534, 65535};
  for (int i = 0; i < 6; ++i) depth.at<uint16_t>(0, i) = edges[i];
  for (cv::Mat* m : {&color, &grey, &rgba})
    for (size_t i = 0; i < m->total() * m->channels(); ++i) m->data[i] = static_cast<uint8_t>(rng.below(256));
  cv::Mat grey_rgb, rgba_rgb;
  cv::merge(std::vector<cv::Mat>{grey, grey, grey}, grey_rgb);
  cv::mixChannels(rgba, rgba_rgb = cv::Mat(rgba.size(), CV_8UC3), {0, 0, 1, 1, 2, 2});
  for (int level : {-1, 0, 1, 6, 9}) {
    SCOPED_TRACE("level " + std::to_string(level));
    std::vector<uint8_t> png = encode_png(depth, level);
    EXPECT_EQ(cv::norm(decode_depth_image(png.data(), png.size(), "d"), depth, cv::NORM_INF), 0);
    png = encode_png(color, level);
    EXPECT_EQ(cv::norm(decode_color_image(png.data(), png.size(), "c"), color, cv::NORM_INF), 0);
    png = encode_png(grey, level);
    EXPECT_EQ(cv::norm(decode_color_image(png.data(), png.size(), "g"), grey_rgb, cv::NORM_INF), 0);
    png = encode_png(rgba, level);
    EXPECT_EQ(cv::norm(decode_color_image(png.data(), png.size(), "a"), rgba_rgb, cv::NORM_INF), 0);
  }
  // A non-continuous view (a region of a larger image) is written row by row.
  cv::Mat roi = depth(cv::Rect(3, 2, 20, 10));
  std::vector<uint8_t> png = encode_png(roi);
  EXPECT_EQ(cv::norm(decode_depth_image(png.data(), png.size(), "roi"), roi, cv::NORM_INF), 0);
}

TEST(data, png_writer_filters_rows) {
  // A tilted plane's depth (d = 1000 + 3u + 2v mm): no two rows share a run of values, so deflate alone at level
  // 1 keeps almost a tenth of the bytes (58.9 kB of 614 kB: the writer without row filters); with a row
  // filter each row is nearly one repeated step, and the file is a small fraction of that.
  cv::Mat plane(480, 640, CV_16UC1);
  for (int v = 0; v < plane.rows; ++v)
    for (int u = 0; u < plane.cols; ++u) plane.at<uint16_t>(v, u) = static_cast<uint16_t>(1000 + 3 * u + 2 * v);
  const size_t raw_bytes = plane.total() * 2;
  for (int level : {-1, 1}) {
    const size_t bytes = encode_png(plane, level).size();
    EXPECT_LT(bytes, raw_bytes / 40) << "level " << level << ": " << bytes << " bytes of " << raw_bytes;
  }
}

TEST(data, png_writer_rejects_what_it_cannot_write) {
  EXPECT_NE(error_of([] { encode_png(cv::Mat(4, 4, CV_32FC1, cv::Scalar(0))); }).find("unsupported"),
            std::string::npos);
  EXPECT_NE(error_of([] { encode_png(cv::Mat(4, 4, CV_8UC3), 10); }).find("compression level 10"), std::string::npos);
  EXPECT_NE(error_of([] { encode_png(cv::Mat(0, 0, CV_8UC3)); }).find("empty"), std::string::npos);
  // What libpng itself refuses (wider than its limit of 1,000,000 pixels) comes back through its error callback.
  const std::string wide = error_of([] { encode_png(cv::Mat(1, 1000001, CV_8UC1, cv::Scalar(0))); });
  EXPECT_NE(wide.find("encode_png: libpng: "), std::string::npos) << wide;
  EXPECT_NE(wide.find("width"), std::string::npos) << wide;
  test::TempDir dir;
  const fs::path target = dir.path() / "no-such-folder" / "x.png";
  EXPECT_NE(error_of([&] { write_png(target, cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)), 11); }).find(target.string()),
            std::string::npos);
}

TEST(data, truncated_and_corrupt_images_are_errors_naming_the_file) {
  test::TempDir dir;
  cv::Mat depth(48, 64, CV_16UC1, cv::Scalar(1234));
  std::vector<uint8_t> png = encode_png(depth);
  write_file_atomic(dir.path() / "trunc.depth.png", png.data(), png.size() / 2);
  EXPECT_NE(error_of([&] { read_depth_image(dir.path() / "trunc.depth.png"); }).find("trunc.depth.png"),
            std::string::npos);
  write_file_atomic(dir.path() / "junk.color.png", std::string("this is not an image"));
  EXPECT_NE(error_of([&] { read_color_image(dir.path() / "junk.color.png"); }).find("junk.color.png"),
            std::string::npos);
  write_file_atomic(dir.path() / "empty.color.png", std::string());
  EXPECT_NE(error_of([&] { read_color_image(dir.path() / "empty.color.png"); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([&] { read_color_image(dir.path() / "missing.color.png"); }).find("missing.color.png"),
            std::string::npos);
}

// Issue 18's fuzzing: stb_image decodes GIF, BMP, PSD, TGA, HDR, PIC and PNM too, and allocates what a header
// claims; the readers take PNG (and JPEG for colour) by signature and refuse absurd sizes from the header.
TEST(data, images_of_other_formats_or_absurd_sizes_are_refused_before_decoding) {
  auto color_error = [](const std::vector<uint8_t>& b) {
    return error_of([&] { decode_color_image(b.data(), b.size(), "x.color.png"); });
  };
  auto depth_error = [](const std::vector<uint8_t>& b) {
    return error_of([&] { decode_depth_image(b.data(), b.size(), "x.depth.png"); });
  };
  const std::string gif("GIF89a\x01\x00\x01\x00\x80\x00\x00", 13);  // a 1 x 1 GIF's start
  std::string e = color_error(std::vector<uint8_t>(gif.begin(), gif.end()));
  EXPECT_NE(e.find("x.color.png: not a PNG or JPEG file"), std::string::npos) << e;
  const std::vector<uint8_t> jpeg = {0xFF, 0xD8, 0xFF, 0xD9};
  e = depth_error(jpeg);
  EXPECT_NE(e.find("x.depth.png: not a PNG file"), std::string::npos) << e;
  // A real 16384 x 8 PNG decodes; its header edited to claim 20000 x 8, or 9000 x 9000 (more than 8192 x 8192
  // pixels), is refused from the header.
  const cv::Mat wide(8, kMaxImageSide, CV_16UC1, cv::Scalar(7));
  std::vector<uint8_t> png = encode_png(wide);
  EXPECT_EQ(decode_depth_image(png.data(), png.size(), "wide.png").cols, kMaxImageSide);
  auto claim = [&](uint32_t w, uint32_t h) {
    std::vector<uint8_t> b = png;
    for (int i = 0; i < 4; ++i) {
      b[16 + i] = static_cast<uint8_t>(w >> (24 - 8 * i));  // IHDR width, then height (big-endian)
      b[20 + i] = static_cast<uint8_t>(h >> (24 - 8 * i));
    }
    return b;
  };
  e = depth_error(claim(20000, 8));
  EXPECT_NE(e.find("image of 20000 x 8 pixels: larger than 16384 pixels a side"), std::string::npos) << e;
  e = color_error(claim(9000, 9000));
  EXPECT_NE(e.find("image of 9000 x 9000 pixels"), std::string::npos) << e;
  // A PNG cut inside a chunk is named as truncated before the decoder sees it.
  png.resize(png.size() - 20);
  e = depth_error(png);
  EXPECT_NE(e.find("truncated PNG: chunk 'IDAT'"), std::string::npos) << e;
}

TEST(data, npy_round_trip_and_header) {
  test::TempDir dir;
  cv::Mat coords(5, 7, CV_32FC3);
  for (int i = 0; i < 5 * 7 * 3; ++i) coords.ptr<float>()[i] = 0.5f * i;
  coords.at<cv::Vec3f>(2, 3) = cv::Vec3f(NAN, NAN, NAN);
  write_npy(dir.path() / "c.npy", coords);
  std::string bytes = read_file_text(dir.path() / "c.npy");
  EXPECT_EQ(bytes.substr(1, 5), "NUMPY");
  EXPECT_NE(bytes.find("'shape': (5, 7, 3)"), std::string::npos);
  size_t header_len = static_cast<uint8_t>(bytes[8]) | (static_cast<uint8_t>(bytes[9]) << 8);
  EXPECT_EQ((10 + header_len) % 64, 0u);
  cv::Mat back = read_npy(dir.path() / "c.npy");
  ASSERT_EQ(back.type(), CV_32FC3);
  EXPECT_TRUE(std::isnan(back.at<cv::Vec3f>(2, 3)[0]));
  EXPECT_EQ(back.at<cv::Vec3f>(4, 6)[2], coords.at<cv::Vec3f>(4, 6)[2]);
}

}  // namespace scr
