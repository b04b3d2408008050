// Shape-indexed features of one SDM stage, shared by training and inference so
// both see exactly the same pixels.
//
// Represents: (1) PreparedFace: the image region around a starting shape,
// resampled once (INTER_AREA) to about the scale of the normalised frame so the
// per-stage warps never alias; (2) describe_shape(): for a current shape, the
// similarity T to the reference shape, the face warped by T into the part of the
// canvas the patches cover (canvas_warp.h), and one 128-value descriptor per
// landmark at the canvas pixel corner nearest to each normalised point. The
// corners are returned: a stage regresses the offset from those corners (not
// from the unrounded points), so rounding to the pixel grid costs no accuracy.
// Requires: a CV_8UC1 image; a finite shape.
// Thread safety: FeatureScratch belongs to one thread; functions are reentrant.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "landmarks/descriptor.h"
#include "landmarks/shape.h"

namespace ft {

// Geometry of the normalised frame: the reference (mean) shape in canvas pixels.
struct FaceFrame {
  Shape reference;
  int canvas_width = 0, canvas_height = 0;
};

struct PreparedFace {
  cv::Mat image;              // CV_8UC1; may borrow the source image's memory
  Similarity image_to_local;  // source image pixels -> pixels of `image`
};

PreparedFace prepare_face(const cv::Mat& gray, const Shape& start, const FaceFrame& frame);

struct FeatureScratch {
  std::vector<float> canvas;  // canvas_height x (canvas_width + kCanvasPad), only the warped spans hold samples
  CanvasSpans warped, described;
  OrientationPlanes planes;
};

struct StageInput {
  Similarity to_canvas;  // source image -> canvas
  Shape corners;         // canvas pixel corners the descriptors sit on (x.5 values)
};

// Fills descriptors (kShapePoints x kDescriptorSize floats, row per point), or
// with `points` (ascending indices) only those points' rows, in that order; the
// corners are every point's either way.
StageInput describe_shape(const PreparedFace& face, const Shape& shape, const FaceFrame& frame, int cell,
                          DescriptorNorm norm, FeatureScratch& scratch, float* descriptors,
                          const std::vector<int>& points = {});

// describe_shape() is these four steps in this order (a benchmark times them
// one by one: `facetrack bench-landmarks`).
struct PlacedPatches {
  StageInput input;
  int corner_x[kShapePoints], corner_y[kShapePoints];  // the described points' corners, packed
  int count = 0;
};
// The similarity, the corners and the canvas spans the patches cover.
PlacedPatches place_patches(const Shape& shape, const FaceFrame& frame, int cell, const std::vector<int>& points,
                            FeatureScratch& scratch);
// The face sampled into the spans (and their rim).
void sample_patches(const PreparedFace& face, const PlacedPatches& placed, const FaceFrame& frame,
                    FeatureScratch& scratch);
// The orientation planes of the patches' pixels.
void orient_patches(const FaceFrame& frame, FeatureScratch& scratch);
// The descriptors.
void bin_patches(const PlacedPatches& placed, int cell, DescriptorNorm norm, const FeatureScratch& scratch,
                 float* descriptors);

}  // namespace ft
