// Test helper: pushes one 8-bit gray image through the C ABI and returns the
// published state (gtest failures on any error).
// Thread safety: one thread per tracker, like ft_push_frame.
#pragma once

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "facetrack.h"

namespace ft::test {

inline ft_state push_gray(ft_tracker* t, const cv::Mat& gray, int64_t ts) {
  ft_frame f;
  ft_frame_init(&f);
  f.data = gray.data;
  f.width = gray.cols;
  f.height = gray.rows;
  f.stride = static_cast<int32_t>(gray.step[0]);
  f.format = FT_PIXEL_GRAY8;
  f.timestamp_us = ts;
  EXPECT_EQ(ft_push_frame(t, &f), FT_OK) << ft_tracker_error(t);
  ft_state s;
  s.struct_size = sizeof(s);
  EXPECT_EQ(ft_get_state(t, &s), FT_OK);
  return s;
}

}  // namespace ft::test
