// The image stage against OpenCV's own conversions, for every pixel format,
// with padded strides; zero-copy where the format already holds gray.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "frame_test_util.h"
#include "image/gray_image.h"

namespace {

using ft::test::kH;
using ft::test::kPad;
using ft::test::kW;
using ft::test::make_frame;

cv::Mat random_bgr() { return ft::test::random_bgr(7); }

// Copies `packed` (rows of row_bytes) into a buffer with kPad bytes after each row.
std::vector<unsigned char> with_padding(const cv::Mat& packed, int rows, int row_bytes, int& stride) {
  stride = row_bytes + kPad;
  std::vector<unsigned char> buf(static_cast<size_t>(stride) * rows, 0xEE);
  for (int y = 0; y < rows; ++y) std::memcpy(&buf[static_cast<size_t>(y) * stride], packed.ptr(y), row_bytes);
  return buf;
}

void expect_same(const cv::Mat& a, const cv::Mat& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

void check_packed(ft::PixelFormat format, int code_from_bgr, int code_to_gray, int channels) {
  cv::Mat bgr = random_bgr(), packed, expected;
  cv::cvtColor(bgr, packed, code_from_bgr);
  cv::cvtColor(packed, expected, code_to_gray);
  int stride = 0;
  auto buf = with_padding(packed, kH, kW * channels, stride);
  ft::Frame f = make_frame(buf.data(), stride, format);
  ft::validate_frame(f);
  cv::Mat scratch;
  expect_same(ft::to_gray(f, scratch), expected);
}

TEST(GrayImage, Gray8IsZeroCopy) {
  cv::Mat bgr = random_bgr(), gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  int stride = 0;
  auto buf = with_padding(gray, kH, kW, stride);
  ft::Frame f = make_frame(buf.data(), stride, ft::PixelFormat::kGray8);
  cv::Mat scratch;
  cv::Mat out = ft::to_gray(f, scratch);
  EXPECT_EQ(out.data, buf.data());
  expect_same(out, gray);
}

TEST(GrayImage, Rgb24) { check_packed(ft::PixelFormat::kRgb24, cv::COLOR_BGR2RGB, cv::COLOR_RGB2GRAY, 3); }
TEST(GrayImage, Rgba32) { check_packed(ft::PixelFormat::kRgba32, cv::COLOR_BGR2RGBA, cv::COLOR_RGBA2GRAY, 4); }
TEST(GrayImage, Bgra32) { check_packed(ft::PixelFormat::kBgra32, cv::COLOR_BGR2BGRA, cv::COLOR_BGRA2GRAY, 4); }

TEST(GrayImage, Bgr24MatchesOpenCv) {
  cv::Mat bgr = random_bgr(), expected;
  cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
  int stride = 0;
  auto buf = with_padding(bgr, kH, kW * 3, stride);
  ft::Frame f = make_frame(buf.data(), stride, ft::PixelFormat::kBgr24);
  cv::Mat scratch;
  expect_same(ft::to_gray(f, scratch), expected);
}

TEST(GrayImage, YuyvMatchesOpenCv) {
  cv::Mat yuyv(kH, kW, CV_8UC2), expected;
  cv::RNG(3).fill(yuyv, cv::RNG::UNIFORM, 0, 256);
  cv::cvtColor(yuyv, expected, cv::COLOR_YUV2GRAY_YUYV);
  int stride = 0;
  auto buf = with_padding(yuyv, kH, kW * 2, stride);
  ft::Frame f = make_frame(buf.data(), stride, ft::PixelFormat::kYuyv);
  ft::validate_frame(f);
  cv::Mat scratch;
  expect_same(ft::to_gray(f, scratch), expected);
}

void check_planar(ft::PixelFormat format, int code_to_gray) {
  // Planar YUV as OpenCV stores it: one CV_8UC1 Mat of height * 3 / 2 rows.
  cv::Mat yuv(kH * 3 / 2, kW, CV_8UC1), expected;
  cv::RNG(5).fill(yuv, cv::RNG::UNIFORM, 0, 256);
  cv::cvtColor(yuv, expected, code_to_gray);
  ft::Frame f = make_frame(yuv.data, kW, format);
  ft::validate_frame(f);
  EXPECT_EQ(ft::frame_byte_size(f), yuv.total());
  cv::Mat scratch;
  cv::Mat out = ft::to_gray(f, scratch);
  EXPECT_EQ(out.data, yuv.data);  // the Y plane, no copy
  expect_same(out, expected);
}

TEST(GrayImage, Nv12MatchesOpenCv) { check_planar(ft::PixelFormat::kNv12, cv::COLOR_YUV2GRAY_NV12); }
TEST(GrayImage, I420MatchesOpenCv) { check_planar(ft::PixelFormat::kI420, cv::COLOR_YUV2GRAY_I420); }

TEST(GrayImage, ValidationNamesTheProblem) {
  unsigned char px[16] = {};
  ft::Frame f = make_frame(px, 1, ft::PixelFormat::kGray8);
  f.width = 4;
  f.height = 4;
  f.stride = 3;
  try {
    ft::validate_frame(f);
    FAIL() << "stride 3 < width 4 accepted";
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kBadStride);
    EXPECT_NE(std::string(e.what()).find("stride 3"), std::string::npos) << e.what();
  }
}

}  // namespace
