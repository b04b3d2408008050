// Test helpers: push one image through the C ABI and return the published
// state (gtest failures on any error).
// Thread safety: one thread per tracker, like ft_push_frame.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "facetrack.h"

namespace ft::test {

// The published state (gtest failure on an error).
inline ft_state state_of(ft_tracker* t) {
  ft_state s;
  s.struct_size = sizeof(s);
  EXPECT_EQ(ft_get_state(t, &s), FT_OK);
  return s;
}

// Pushes one image of the given FT_PIXEL_* format (8-bit gray or 3-byte BGR as a
// camera hands it over) and returns the published state.
inline ft_state push_image(ft_tracker* t, const cv::Mat& image, int32_t pixel_format, int64_t ts) {
  ft_frame f;
  ft_frame_init(&f);
  f.data = image.data;
  f.width = image.cols;
  f.height = image.rows;
  f.stride = static_cast<int32_t>(image.step[0]);
  f.format = pixel_format;
  f.timestamp_us = ts;
  EXPECT_EQ(ft_push_frame(t, &f), FT_OK) << ft_tracker_error(t);
  return state_of(t);
}

inline ft_state push_gray(ft_tracker* t, const cv::Mat& gray, int64_t ts) {
  return push_image(t, gray, FT_PIXEL_GRAY8, ts);
}

}  // namespace ft::test
