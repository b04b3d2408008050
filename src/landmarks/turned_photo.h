// A labelled photo's face turned about the vertical image axis, or nodded about
// the horizontal one (evaluation and training data).
//
// Represents: the stills-warped-by-yaw stand-in for a video of a turning head
// (there is none annotated here), and stills nodded up or down. A face's 68
// fitted 3D points (AFLW2000-3D labels.csv: image x, y and depth z, larger =
// nearer, weak perspective) are turned about their centroid's vertical (or
// horizontal) axis, and the photo is warped piecewise
// affinely over a Delaunay triangulation of the points and eight fixed anchors on
// the frame's border, farther triangles drawn first, so the far cheek (or the
// brow or chin nodded away) folds under the near side. Hair, ears and the head's
// outline beyond the jaw do not turn: it
// shows a face turning in a head that does not, and says nothing of the
// occluded side's texture (it is stretched, not revealed).
// Requires: a CV_8UC1 or CV_8UC3 photo; the points inside it.
// Promises: an image of the photo's size and type, the turned points'
// projections (the labels' own 3D convention: the jaw follows the 3D face), and
// any other 2D points of the photo (another annotation of the same face) carried
// by the same piecewise affine map as the pixels under them, so they stay on
// the image features they marked (a point the fold hides goes where its
// triangle goes, under the near side).
// Thread safety: pure functions.
#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>

#include "landmarks/shape.h"

namespace ft {

using Points3d = std::array<cv::Point3f, kShapePoints>;

struct TurnedPhoto {
  cv::Mat image;
  Shape points;                         // the turned 3D points' projections
  std::vector<cv::Point2f> carried;     // the `carried` points moved with the pixels under them
};

// The face turned by delta_deg about the vertical axis through the points'
// centroid; delta_deg > 0 turns it further toward the side its nose already
// points to (further from frontal), < 0 back toward frontal and beyond.
// `carried`: further points of the photo to move with it (e.g. a hand annotation).
TurnedPhoto turned_photo(const cv::Mat& photo, const Points3d& points, float delta_deg,
                         const std::vector<cv::Point2f>& carried = {});

// The face nodded by delta_deg about the horizontal axis through the points'
// centroid: delta_deg > 0 lifts it (the nose rises in the image, the chin comes
// forward), < 0 lowers it.
TurnedPhoto nodded_photo(const cv::Mat& photo, const Points3d& points, float delta_deg,
                         const std::vector<cv::Point2f>& carried = {});

// A turn one degree a frame (delta_deg per frame, > 0 = further from frontal):
// out to +out, held kTurnHeldFrames frames, back to -back, and out again to 0.
constexpr int kTurnHeldFrames = 5;
std::vector<float> turn_schedule(int out, int back);

}  // namespace ft
