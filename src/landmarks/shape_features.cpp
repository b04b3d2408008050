#include "landmarks/shape_features.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "landmarks/canvas_warp.h"

namespace ft {

namespace {

// Below this scale the image is first reduced with area averaging; above it the
// canvas warp's bilinear interpolation alone is alias-free enough.
constexpr float kPrescaleBelow = 0.9f;
// Margin around the starting shape's box kept in the prepared region, in box sizes.
constexpr float kRegionMargin = 0.4f;

cv::Rect region_around(const Shape& s, const cv::Size& image_size) {
  cv::Rect2f box = bounding_box(s);
  float side = std::max(box.width, box.height);
  float m = kRegionMargin * side + 2.0f;
  cv::Rect r(static_cast<int>(std::floor(box.x - m)), static_cast<int>(std::floor(box.y - m)),
             static_cast<int>(std::ceil(box.width + 2 * m)), static_cast<int>(std::ceil(box.height + 2 * m)));
  r &= cv::Rect(0, 0, image_size.width, image_size.height);
  return r;
}

}  // namespace

PreparedFace prepare_face(const cv::Mat& gray, const Shape& start, const FaceFrame& frame) {
  PreparedFace out;
  cv::Rect region = region_around(start, gray.size());
  if (region.width < 2 || region.height < 2) {  // shape entirely off the image: keep a 2x2 replica
    region = cv::Rect(std::clamp(region.x, 0, gray.cols - 2), std::clamp(region.y, 0, gray.rows - 2), 2, 2);
  }
  float scale = estimate_similarity(start, frame.reference).scale();
  cv::Mat roi = gray(region);
  Similarity shift;
  shift.tx = static_cast<float>(-region.x);
  shift.ty = static_cast<float>(-region.y);
  // Reduce by an integer factor (OpenCV's fast area-averaging path); the canvas
  // warp does the rest, between about 0.67x and 1.5x.
  int factor = std::isfinite(scale) && scale > 0.0f ? static_cast<int>(std::lround(1.0f / scale)) : 1;
  factor = std::clamp(factor, 1, 16);
  if (scale >= kPrescaleBelow || factor < 2) {
    out.image = roi;
    out.image_to_local = shift;
    return out;
  }
  cv::Rect whole(0, 0, roi.cols / factor * factor, roi.rows / factor * factor);
  const float k = 1.0f / static_cast<float>(factor);
  cv::resize(roi(whole), out.image, cv::Size(whole.width / factor, whole.height / factor), 0, 0, cv::INTER_AREA);
  // Area averaging by k maps pixel centres as x' = (x + 0.5) * k - 0.5.
  Similarity down;
  down.a = k;
  down.tx = down.ty = 0.5f * k - 0.5f;
  out.image_to_local = shift.then(down);
  return out;
}

PlacedPatches place_patches(const Shape& shape, const FaceFrame& frame, int cell, const std::vector<int>& points,
                            FeatureScratch& scratch) {
  PlacedPatches placed;
  StageInput& in = placed.input;
  in.to_canvas = estimate_similarity(shape, frame.reference);
  const int w = frame.canvas_width, h = frame.canvas_height;
  // Clamp far-off points so the integer conversion stays defined; their patch is then empty.
  const float limit = static_cast<float>(4 * std::max(w, h));
  int* corner_x = placed.corner_x;
  int* corner_y = placed.corner_y;
  for (int i = 0; i < kShapePoints; ++i) {
    cv::Point2f q = in.to_canvas.apply(shape[i]);
    corner_x[i] = static_cast<int>(std::floor(std::clamp(q.x, -limit, limit)));
    corner_y[i] = static_cast<int>(std::floor(std::clamp(q.y, -limit, limit)));
    in.corners[i] = {static_cast<float>(corner_x[i]) + 0.5f, static_cast<float>(corner_y[i]) + 0.5f};
  }
  // Only the described points' corners, packed in order.
  placed.count = kShapePoints;
  if (!points.empty()) {
    placed.count = static_cast<int>(points.size());
    for (int k = 0; k < placed.count; ++k) {
      const int i = points[static_cast<size_t>(k)];
      corner_x[k] = corner_x[i];
      corner_y[k] = corner_y[i];
    }
  }
  // The descriptors read their patches' pixels; the gradients also those pixels' neighbours.
  scratch.described.build(corner_x, corner_y, placed.count, 2 * cell, interior(w, h));
  scratch.warped.grow_from(scratch.described, w, h);
  return placed;
}

void sample_patches(const PreparedFace& face, const PlacedPatches& placed, const FaceFrame& frame,
                    FeatureScratch& scratch) {
  const int w = frame.canvas_width, h = frame.canvas_height;
  const size_t stride = static_cast<size_t>(w) + kCanvasPad;
  if (scratch.canvas.size() < stride * static_cast<size_t>(h)) scratch.canvas.resize(stride * static_cast<size_t>(h));
  warp_spans(face.image, placed.input.to_canvas.inverse().then(face.image_to_local), scratch.warped,
             scratch.canvas.data(), stride);
}

void orient_patches(const FaceFrame& frame, FeatureScratch& scratch) {
  const size_t stride = static_cast<size_t>(frame.canvas_width) + kCanvasPad;
  scratch.planes.compute(scratch.canvas.data(), stride, frame.canvas_width, frame.canvas_height, scratch.described);
}

void bin_patches(const PlacedPatches& placed, int cell, DescriptorNorm norm, const FeatureScratch& scratch,
                 float* descriptors) {
  describe_points(scratch.planes, placed.corner_x, placed.corner_y, placed.count, cell, descriptors, norm);
}

StageInput describe_shape(const PreparedFace& face, const Shape& shape, const FaceFrame& frame, int cell,
                          DescriptorNorm norm, FeatureScratch& scratch, float* descriptors,
                          const std::vector<int>& points) {
  const PlacedPatches placed = place_patches(shape, frame, cell, points, scratch);
  sample_patches(face, placed, frame, scratch);
  orient_patches(frame, scratch);
  bin_patches(placed, cell, norm, scratch, descriptors);
  return placed.input;
}

}  // namespace ft
