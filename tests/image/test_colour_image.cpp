// The image stage's colour output against OpenCV's own conversions, for every
// pixel format, with padded strides (and chroma rows at half the stride for I420).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "frame_test_util.h"
#include "image/colour_image.h"
#include "image/gray_image.h"

namespace {

using ft::test::kH;
using ft::test::kPad;
using ft::test::kW;

cv::Mat random_bgr() { return ft::test::random_bgr(11); }

ft::Frame make_frame(const std::vector<unsigned char>& buf, int stride, ft::PixelFormat format) {
  return ft::test::make_frame(buf.data(), stride, format);
}

// Rows of `row_bytes` from `src` (packed) into `dst` at `stride`, from byte `at`.
void copy_rows(const unsigned char* src, int rows, int row_bytes, std::vector<unsigned char>& dst, size_t at, int stride) {
  for (int y = 0; y < rows; ++y)
    std::memcpy(&dst[at + static_cast<size_t>(y) * stride], src + static_cast<size_t>(y) * row_bytes, row_bytes);
}

void expect_bgr(const ft::Frame& f, const cv::Mat& expected) {
  ft::validate_frame(f);
  cv::Mat scratch;
  const cv::Mat got = ft::to_bgr(f, scratch);
  ASSERT_EQ(got.type(), CV_8UC3);
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_EQ(cv::norm(got, expected, cv::NORM_INF), 0.0);
}

void check_packed(ft::PixelFormat format, int code_from_bgr, int code_to_bgr, int channels) {
  cv::Mat packed, expected;
  cv::cvtColor(random_bgr(), packed, code_from_bgr);
  cv::cvtColor(packed, expected, code_to_bgr);
  const int stride = kW * channels + kPad;
  std::vector<unsigned char> buf(static_cast<size_t>(stride) * kH, 0xEE);
  copy_rows(packed.data, kH, kW * channels, buf, 0, stride);
  expect_bgr(make_frame(buf, stride, format), expected);
}

}  // namespace

TEST(ColourImage, Gray8HasNoColour) {
  std::vector<unsigned char> buf(static_cast<size_t>(kW) * kH, 0x40);
  cv::Mat scratch;
  EXPECT_TRUE(ft::to_bgr(make_frame(buf, kW, ft::PixelFormat::kGray8), scratch).empty());
}

TEST(ColourImage, Bgr24IsAViewOfTheFrame) {
  const cv::Mat bgr = random_bgr();
  const int stride = kW * 3 + kPad;
  std::vector<unsigned char> buf(static_cast<size_t>(stride) * kH, 0xEE);
  copy_rows(bgr.data, kH, kW * 3, buf, 0, stride);
  cv::Mat scratch;
  const cv::Mat got = ft::to_bgr(make_frame(buf, stride, ft::PixelFormat::kBgr24), scratch);
  EXPECT_EQ(got.data, buf.data());
  EXPECT_EQ(cv::norm(got, bgr, cv::NORM_INF), 0.0);
}

TEST(ColourImage, PackedFormatsMatchOpenCv) {
  check_packed(ft::PixelFormat::kRgb24, cv::COLOR_BGR2RGB, cv::COLOR_RGB2BGR, 3);
  check_packed(ft::PixelFormat::kRgba32, cv::COLOR_BGR2RGBA, cv::COLOR_RGBA2BGR, 4);
  check_packed(ft::PixelFormat::kBgra32, cv::COLOR_BGR2BGRA, cv::COLOR_BGRA2BGR, 4);
}

TEST(ColourImage, YuyvMatchesOpenCv) {
  // YUYV from BGR is not an OpenCV conversion: any bytes are a valid YUYV image.
  cv::Mat yuyv(kH, kW, CV_8UC2), expected;
  cv::RNG(5).fill(yuyv, cv::RNG::UNIFORM, 0, 256);
  cv::cvtColor(yuyv, expected, cv::COLOR_YUV2BGR_YUYV);
  const int stride = kW * 2 + kPad;
  std::vector<unsigned char> buf(static_cast<size_t>(stride) * kH, 0xEE);
  copy_rows(yuyv.data, kH, kW * 2, buf, 0, stride);
  expect_bgr(make_frame(buf, stride, ft::PixelFormat::kYuyv), expected);
}

TEST(ColourImage, PlanarYuvMatchesOpenCvAtAPaddedStride) {
  cv::Mat i420, expected_i420, nv12(kH * 3 / 2, kW, CV_8UC1), expected_nv12;
  cv::cvtColor(random_bgr(), i420, cv::COLOR_BGR2YUV_I420);  // kW-wide rows: Y, then U, V as quarter planes
  cv::cvtColor(i420, expected_i420, cv::COLOR_YUV2BGR_I420);
  const unsigned char* u = i420.data + kW * kH;
  const unsigned char* v = u + (kW / 2) * (kH / 2);
  std::memcpy(nv12.data, i420.data, static_cast<size_t>(kW) * kH);
  for (int i = 0; i < (kW / 2) * (kH / 2); ++i) {
    nv12.data[kW * kH + 2 * i] = u[i];
    nv12.data[kW * kH + 2 * i + 1] = v[i];
  }
  cv::cvtColor(nv12, expected_nv12, cv::COLOR_YUV2BGR_NV12);
  const int stride = kW + kPad;  // even, as I420 requires
  std::vector<unsigned char> buf_i420(static_cast<size_t>(stride) * kH * 3 / 2, 0xEE);
  copy_rows(i420.data, kH, kW, buf_i420, 0, stride);
  const size_t chroma = static_cast<size_t>(stride) * kH, quarter = static_cast<size_t>(stride / 2) * (kH / 2);
  copy_rows(u, kH / 2, kW / 2, buf_i420, chroma, stride / 2);
  copy_rows(v, kH / 2, kW / 2, buf_i420, chroma + quarter, stride / 2);
  expect_bgr(make_frame(buf_i420, stride, ft::PixelFormat::kI420), expected_i420);
  std::vector<unsigned char> buf_nv12(static_cast<size_t>(stride) * kH * 3 / 2, 0xEE);
  copy_rows(nv12.data, kH * 3 / 2, kW, buf_nv12, 0, stride);
  expect_bgr(make_frame(buf_nv12, stride, ft::PixelFormat::kNv12), expected_nv12);
}
