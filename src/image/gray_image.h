// Frame validation and conversion to 8-bit gray, the input of every later stage.
//
// Represents: the image stage. validate_frame() checks an ft::Frame against the
// documented layout (dimensions, stride, format, plane sizes) and throws
// ft::Error with a status naming the problem. to_gray() then returns a CV_8UC1
// view of the frame's luminance: zero-copy for GRAY8 and for the Y plane of
// NV12/I420, a conversion into `scratch` for the packed formats.
// Requires: a frame that passed validate_frame(); the frame's memory stays valid
// while the returned Mat is used (zero-copy views borrow it).
// Thread safety: pure functions; `scratch` belongs to the caller.
#pragma once

#include <opencv2/core.hpp>

#include "image/frame.h"

namespace ft {

// Bytes per pixel of the first plane (2 for YUYV, 1 for the planar YUV formats).
int bytes_per_pixel(PixelFormat format);

// Bytes the frame's data must hold, all planes included.
size_t frame_byte_size(const Frame& frame);

void validate_frame(const Frame& frame);

cv::Mat to_gray(const Frame& frame, cv::Mat& scratch);

}  // namespace ft
