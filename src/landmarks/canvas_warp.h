// The part of a stage's canvas its descriptors read, and the face warped into
// just that part.
//
// Represents: CanvasSpans, for each canvas row, the merged x-intervals covered
// by the descriptor patches of the current points (squares of 4*cell pixels
// around each point's pixel corner, optionally grown by a rim); and
// warp_spans(), which fills those pixels of a float canvas with bilinear samples
// of the prepared image (border replicated, as cv::warpAffine with
// BORDER_REPLICATE). The patches leave a third to two thirds of a stage's canvas
// unread (cheeks, forehead, margins; `facetrack bench-landmarks` prints the
// share per stage), so the warp and the orientation planes skip it.
// Requires: a CV_8UC1 image at least 2x2; the canvas buffer at least
// height x stride floats with stride >= width + kCanvasPad (the vector loops may
// write up to kCanvasPad - 1 floats past a span's end).
// Promises: spans of one row are sorted, disjoint and not adjacent; build()
// covers exactly the squares (clipped to `clip`), grow_from() exactly its
// input's pixels and their 4 neighbours (clipped to the canvas).
// Thread safety: CanvasSpans is a value owned by one thread; functions are reentrant.
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "landmarks/shape.h"

namespace ft {

constexpr int kCanvasPad = 16;

struct Span {
  int begin, end;  // [begin, end)
};

class CanvasSpans {
 public:
  // The union of the squares [x - half + 1, x + half] x [y - half + 1, y + half]
  // around each corner (x, y), clipped to `clip` (canvas pixels).
  void build(const int* corner_x, const int* corner_y, int count, int half, const cv::Rect& clip);
  // The pixels of `inner` (built by build()) and their 4 neighbours, in a
  // canvas of width x height: what the gradients of inner's pixels read.
  void grow_from(const CanvasSpans& inner, int width, int height);
  // Every pixel of `clip` (a whole-canvas computation).
  void cover(const cv::Rect& clip);

  int rows() const { return static_cast<int>(first_.size()) - 1; }  // canvas rows 0 .. rows()-1
  const Span* begin(int y) const { return spans_.data() + first_[static_cast<size_t>(y)]; }
  const Span* end(int y) const { return spans_.data() + first_[static_cast<size_t>(y) + 1]; }
  int pixels() const;

 private:
  void append_runs(const uint64_t* row, int words);
  void spans_from_bits(int rows);

  std::vector<int> first_;  // rows + 1 offsets into spans_
  std::vector<Span> spans_;
  std::vector<uint64_t> bits_, mask_;  // covered pixels per row (words_ per row), one square's row
  std::vector<uint64_t> padded_;       // grow_from's copy of its input, widened, after an empty row
  int words_ = 0;
};

// canvas[y * stride + x] = image sampled at canvas_to_image(x, y) for every
// pixel (x, y) of `spans`.
void warp_spans(const cv::Mat& image, const Similarity& canvas_to_image, const CanvasSpans& spans, float* canvas,
                size_t stride);

}  // namespace ft
