// The SIFT-style shape-indexed descriptor: 4x4 cells x 8 orientation bins = 128
// values per landmark, computed directly from image gradients on a canvas that
// holds the face in a similarity-normalised frame (not cv::SIFT, which builds a
// whole scale-space pyramid per call).
//
// Represents: two steps. OrientationPlanes turns a CV_8UC1 canvas into 8 float
// planes per pixel: the gradient magnitude (central differences) split linearly
// between the two nearest of 8 orientation bins (45 degrees each, angle measured
// in the canvas, x right, y down). describe_point() then accumulates a patch of
// 4*cell x 4*cell pixels around a pixel corner into the 4x4 spatial cells with
// trilinear weights (a tent of one cell width in x and in y, times the linear
// orientation split) and a Gaussian window (sigma = 2 * cell, half the patch),
// and normalises: L2, clip at 0.2, L2 again.
// Requires: cell in 1..kMaxCell. Pixels outside the canvas (or on its 1-pixel
// rim, where no central difference exists) contribute nothing.
// Promises: finite output; an all-zero descriptor for a flat patch (no NaN).
// Layout: value (cy * 4 + cx) * 8 + bin, cy/cx the cell row/column.
// Thread safety: OrientationPlanes is a buffer owned by one thread; the functions
// are reentrant.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "landmarks/canvas_warp.h"

namespace ft {

constexpr int kDescriptorSize = 128;
constexpr int kOrientationBins = 8;
constexpr int kMaxCell = 16;
constexpr float kDescriptorClip = 0.2f;

class OrientationPlanes {
 public:
  // Every interior pixel of a CV_8UC1 canvas.
  void compute(const cv::Mat& canvas);
  // Only the pixels of `spans` (clipped to the interior) of a float canvas of
  // width x height, row stride `stride` >= width + kCanvasPad floats; the
  // spans' pixels and their 4 neighbours must hold samples. Other pixels keep
  // what they held: describe_point() must only read inside the spans.
  void compute(const float* canvas, size_t stride, int width, int height, const CanvasSpans& spans);
  // The 8 bin values of pixel (x, y); rows are contiguous.
  const float* pixel(int x, int y) const {
    return &data_[(static_cast<size_t>(y) * width_ + x) * kOrientationBins];
  }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  std::vector<float> data_, magnitude_, angle_, whole_canvas_;
  int width_ = 0, height_ = 0;
};

// Descriptor of the patch centred on the pixel corner (corner_x + 0.5,
// corner_y + 0.5), i.e. between pixels corner_x and corner_x + 1.
void describe_point(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out);

// The canvas pixels that have a central difference: all but the 1-pixel rim.
inline cv::Rect interior(int width, int height) { return {1, 1, std::max(0, width - 2), std::max(0, height - 2)}; }

// Normalise-clip-normalise in place (the SIFT recipe against illumination change).
void normalise_descriptor(float* d);

// atan2 in [0, 2pi) to within 2.1e-4 rad (1/3000 of a bin), branch-free so loops over it vectorise.
float fast_angle(float y, float x);

}  // namespace ft
