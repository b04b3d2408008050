// Conversion of a frame to 8-bit BGR, for the one stage that reads colour.
//
// Represents: the image stage's colour output. The landmark stage fits on gray
// (to_gray); only the CNN face detector, trained on colour photos, reads colour
// (bench/landmarks/turned_heads.txt, twentieth round), and only on the frames
// where it searches, so the conversion is asked for lazily.
// Requires: a frame that passed validate_frame(); the frame's memory stays valid
// while the returned Mat is used (a BGR24 frame is returned as a view of it).
// Promises: a CV_8UC3 BGR image of the frame's size, or an empty Mat for GRAY8
// (no colour to give). Planar YUV (NV12, I420) is converted as OpenCV does for
// those formats, whatever the stride.
// Thread safety: a pure function; `scratch` belongs to the caller.
#pragma once

#include <opencv2/core.hpp>

#include "image/frame.h"

namespace ft {

cv::Mat to_bgr(const Frame& frame, cv::Mat& scratch);

}  // namespace ft
