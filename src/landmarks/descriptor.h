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
// and normalises: L2, clip at 0.2, L2 again (DescriptorNorm::kSift), optionally
// followed by the square root of every value (kRootSift, see below).
// Loops: AVX-512 where the CPU has it (two pixels' bins per 16-float
// register; square roots and the angle's division by refined hardware
// estimates), else AVX2, else portable (hot_loops.h); the three agree to float
// rounding, well inside the fast angle's own error.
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

// How a descriptor's binned values are normalised. kSift: L2, clip at 0.2, L2
// (Lowe's recipe against illumination change). kRootSift: then the square root
// of every value and L2 again, so that a dot product of two descriptors becomes
// the Hellinger kernel of the histograms: a linear regressor on these features
// weighs a change in a weak bin more, one in a dominant bin less (Arandjelovic &
// Zisserman 2012). Stored per stage in the model file.
enum class DescriptorNorm : uint32_t { kSift = 0, kRootSift = 1 };
constexpr uint32_t kDescriptorNormCount = 2;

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
void describe_point(const OrientationPlanes& planes, int corner_x, int corner_y, int cell, float* out,
                    DescriptorNorm norm = DescriptorNorm::kSift);

// describe_point() of `count` corners, descriptor i at out + i * kDescriptorSize
// (the same values; faster than one call per corner).
void describe_points(const OrientationPlanes& planes, const int* corner_x, const int* corner_y, int count, int cell,
                     float* out, DescriptorNorm norm = DescriptorNorm::kSift);

// The canvas pixels that have a central difference: all but the 1-pixel rim.
inline cv::Rect interior(int width, int height) { return {1, 1, std::max(0, width - 2), std::max(0, height - 2)}; }

// Normalise-clip-normalise in place (the SIFT recipe against illumination
// change), then for kRootSift the square root and L2 again.
void normalise_descriptor(float* d, DescriptorNorm norm = DescriptorNorm::kSift);

// atan2 in [0, 2pi) to within 2.1e-4 rad (1/3000 of a bin), branch-free so loops over it vectorise.
float fast_angle(float y, float x);

}  // namespace ft
