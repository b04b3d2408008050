// Test helpers of the image stage's tests: a random BGR image and an ft::Frame
// over a caller's buffer, at the small odd-sized frame both tests use.
// Thread safety: pure functions.
#pragma once

#include <opencv2/core.hpp>

#include "image/frame.h"

namespace ft::test {

constexpr int kW = 38, kH = 26, kPad = 10;  // kPad: bytes after each row of a padded frame

inline cv::Mat random_bgr(int seed) {
  cv::Mat bgr(kH, kW, CV_8UC3);
  cv::RNG rng(static_cast<uint64_t>(seed));
  rng.fill(bgr, cv::RNG::UNIFORM, 0, 256);
  return bgr;
}

inline Frame make_frame(const void* data, int stride, PixelFormat format) {
  Frame f;
  f.data = data;
  f.width = kW;
  f.height = kH;
  f.stride = stride;
  f.format = format;
  return f;
}

}  // namespace ft::test
