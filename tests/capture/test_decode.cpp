// YUYV and MJPEG decode on recorded-style buffers made with OpenCV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/decode.h"
#include "image/gray_image.h"

namespace {

// A smooth test picture: gradients plus a bright square, so JPEG stays close.
cv::Mat test_picture(int w, int h) {
  cv::Mat bgr(h, w, CV_8UC3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      bgr.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uint8_t>(x * 255 / w), static_cast<uint8_t>(y * 255 / h),
                                          static_cast<uint8_t>(128));
  cv::rectangle(bgr, cv::Rect(w / 4, h / 4, w / 4, h / 4), cv::Scalar(240, 240, 240), cv::FILLED);
  return bgr;
}

// Limited-range BT.601 (Y 16..235), what webcams send and what OpenCV's
// YUYV conversion expects.
cv::Vec3d bt601(const cv::Vec3b& bgr) {
  double b = bgr[0], g = bgr[1], r = bgr[2];
  return {16.0 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0,
          128.0 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0,
          128.0 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0};
}

uint8_t clamp8(double v) { return static_cast<uint8_t>(std::lround(std::min(255.0, std::max(0.0, v)))); }

// Packs BGR into YUYV the way a camera does (chroma averaged over each pixel
// pair), with `pad` bytes of padding per row as drivers with aligned lines use.
std::vector<uint8_t> to_yuyv(const cv::Mat& bgr, int pad) {
  int line = bgr.cols * 2 + pad;
  std::vector<uint8_t> out(static_cast<size_t>(line) * bgr.rows, 0xEE);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; x += 2) {
      cv::Vec3d a = bt601(bgr.at<cv::Vec3b>(y, x)), b = bt601(bgr.at<cv::Vec3b>(y, x + 1));
      uint8_t* p = &out[static_cast<size_t>(y) * line + static_cast<size_t>(x) * 2];
      p[0] = clamp8(a[0]);
      p[1] = clamp8((a[1] + b[1]) / 2);
      p[2] = clamp8(b[0]);
      p[3] = clamp8((a[2] + b[2]) / 2);
    }
  return out;
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  cv::Scalar s = cv::mean(d);
  return (s[0] + s[1] + s[2]) / a.channels();
}

TEST(Decode, YuyvNativeKeepsPackedBytesAndTrackerReadsLuma) {
  cv::Mat bgr = test_picture(64, 48);
  auto buf = to_yuyv(bgr, 32);
  ft::CapturedFrame out;
  ASSERT_TRUE(ft::decode_yuyv(buf.data(), buf.size(), 64, 48, 64 * 2 + 32, ft::DecodeTarget::kTrackerNative, 1234, out));
  EXPECT_EQ(out.frame.format, ft::PixelFormat::kYuyv);
  EXPECT_EQ(out.frame.width, 64);
  EXPECT_EQ(out.frame.height, 48);
  EXPECT_EQ(out.frame.timestamp_us, 1234);
  EXPECT_NE(out.frame.data, static_cast<const void*>(buf.data()));  // a copy: the driver buffer is re-queued
  ASSERT_NO_THROW(ft::validate_frame(out.frame));
  cv::Mat scratch;
  cv::Mat gray = ft::to_gray(out.frame, scratch);
  cv::Mat luma(48, 64, CV_8UC1);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) luma.at<uint8_t>(y, x) = clamp8(bt601(bgr.at<cv::Vec3b>(y, x))[0]);
  EXPECT_EQ(cv::norm(gray, luma, cv::NORM_INF), 0.0);  // the tracker sees the camera's luma bytes
}

TEST(Decode, YuyvColorMatchesSource) {
  cv::Mat bgr = test_picture(64, 48);
  auto buf = to_yuyv(bgr, 0);
  ft::CapturedFrame out;
  ASSERT_TRUE(ft::decode_yuyv(buf.data(), buf.size(), 64, 48, 128, ft::DecodeTarget::kColor, 1, out));
  EXPECT_EQ(out.frame.format, ft::PixelFormat::kBgr24);
  ASSERT_EQ(out.storage.type(), CV_8UC3);
  // Chroma is shared by pixel pairs, so allow a few levels.
  EXPECT_LT(mean_abs_diff(out.storage, bgr), 6.0);
}

TEST(Decode, YuyvShortOrOddBufferRejected) {
  cv::Mat bgr = test_picture(64, 48);
  auto buf = to_yuyv(bgr, 0);
  ft::CapturedFrame out;
  EXPECT_FALSE(ft::decode_yuyv(buf.data(), buf.size() - 1, 64, 48, 128, ft::DecodeTarget::kColor, 1, out));
  EXPECT_FALSE(ft::decode_yuyv(buf.data(), buf.size(), 63, 48, 128, ft::DecodeTarget::kColor, 1, out));
  EXPECT_FALSE(ft::decode_yuyv(buf.data(), buf.size(), 64, 48, 100, ft::DecodeTarget::kColor, 1, out));
  EXPECT_FALSE(ft::decode_yuyv(nullptr, buf.size(), 64, 48, 128, ft::DecodeTarget::kColor, 1, out));
  EXPECT_EQ(out.frame.data, nullptr);  // untouched
}

TEST(Decode, MjpegGrayAndColor) {
  cv::Mat bgr = test_picture(96, 64);
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95}));
  ft::CapturedFrame gray, color;
  ASSERT_TRUE(ft::decode_mjpeg(jpeg.data(), jpeg.size(), 96, 64, ft::DecodeTarget::kTrackerNative, 7, gray));
  ASSERT_TRUE(ft::decode_mjpeg(jpeg.data(), jpeg.size(), 96, 64, ft::DecodeTarget::kColor, 7, color));
  EXPECT_EQ(gray.frame.format, ft::PixelFormat::kGray8);
  EXPECT_EQ(color.frame.format, ft::PixelFormat::kBgr24);
  EXPECT_EQ(gray.frame.timestamp_us, 7);
  cv::Mat expected_gray;
  cv::cvtColor(bgr, expected_gray, cv::COLOR_BGR2GRAY);
  EXPECT_LT(mean_abs_diff(gray.storage, expected_gray), 3.0);
  EXPECT_LT(mean_abs_diff(color.storage, bgr), 4.0);
  EXPECT_NO_THROW(ft::validate_frame(color.frame));
}

TEST(Decode, MjpegCorruptTruncatedOrWrongSizeRejected) {
  cv::Mat bgr = test_picture(96, 64);
  std::vector<uint8_t> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", bgr, jpeg));
  ft::CapturedFrame out;
  EXPECT_FALSE(ft::decode_mjpeg(jpeg.data(), jpeg.size(), 640, 480, ft::DecodeTarget::kColor, 1, out));
  std::vector<uint8_t> no_soi(jpeg.begin() + 2, jpeg.end());
  EXPECT_FALSE(ft::decode_mjpeg(no_soi.data(), no_soi.size(), 96, 64, ft::DecodeTarget::kColor, 1, out));
  std::vector<uint8_t> header_only(jpeg.begin(), jpeg.begin() + 20);
  EXPECT_FALSE(ft::decode_mjpeg(header_only.data(), header_only.size(), 96, 64, ft::DecodeTarget::kColor, 1, out));
  std::vector<uint8_t> garbage(500, 0x5A);
  garbage[0] = 0xFF;
  garbage[1] = 0xD8;
  EXPECT_FALSE(ft::decode_mjpeg(garbage.data(), garbage.size(), 96, 64, ft::DecodeTarget::kColor, 1, out));
  EXPECT_EQ(out.frame.data, nullptr);
}

}  // namespace
