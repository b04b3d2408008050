// Shape - 68 landmark points (iBUG 300-W order) and the 2D similarity
// transforms that normalise them.
//
// Represents: a face shape in image pixels (0-based, pixel centres at integers)
// as a fixed array of cv::Point2f, stored contiguously as x0,y0,x1,y1,... so it
// can be viewed as a 136-vector (as_vector). Similarity is p -> [a -b; b a] p + t.
// Promises: estimate_similarity() is the least-squares (Umeyama, no reflection)
// fit; mirror_shape() applies the 68-point left/right index map for a
// horizontally flipped image.
// Thread safety: value types and pure functions.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace ft {

constexpr int kShapePoints = 68;  // iBUG 300-W markup (FT_LANDMARK_COUNT)
constexpr int kLeftEyeOuter = 36;   // 0-based; inter-ocular distance = |p36 - p45|
constexpr int kRightEyeOuter = 45;

using Shape = std::array<cv::Point2f, kShapePoints>;

inline Eigen::Map<Eigen::VectorXf> as_vector(Shape& s) { return {&s[0].x, 2 * kShapePoints}; }
inline Eigen::Map<const Eigen::VectorXf> as_vector(const Shape& s) { return {&s[0].x, 2 * kShapePoints}; }

struct Similarity {
  float a = 1.0f, b = 0.0f, tx = 0.0f, ty = 0.0f;

  cv::Point2f apply(cv::Point2f p) const { return {a * p.x - b * p.y + tx, b * p.x + a * p.y + ty}; }
  float scale() const;
  float angle_rad() const;
  Similarity inverse() const;
  Similarity then(const Similarity& next) const;  // next(this(p))
  cv::Matx23f matrix() const { return {a, -b, tx, b, a, ty}; }
};

Shape transform(const Similarity& t, const Shape& s);

// Least-squares similarity mapping `from` onto `to`.
Similarity estimate_similarity(const Shape& from, const Shape& to);

// Index of each point's mirror partner (e.g. 36 <-> 45, 48 <-> 54).
const std::array<int, kShapePoints>& mirror_index();

// The shape as seen in the image flipped left-right (width in pixels).
Shape mirror_shape(const Shape& s, int image_width);

float inter_ocular(const Shape& s);

// One eye's landmarks (iBUG 0-based): its two corners and its lid points as
// {upper, lower} pairs.
struct EyeLandmarks {
  int corners[2];
  int lids[2][2];
};
// Points 36-41 (the eye on the image's left, the subject's right) and 42-47.
constexpr EyeLandmarks kEyes[2] = {{{36, 39}, {{37, 41}, {38, 40}}}, {{42, 45}, {{43, 47}, {44, 46}}}};

// The eye's lid gap as a share of its width: the mean length of its two lid
// pairs over the distance of its corners (0 = shut; about 0.3 for an open
// eye). 0 when the corners coincide.
float eye_aspect(const Shape& s, const EyeLandmarks& eye);

// The mean of the shapes (generalised Procrustes: each shape similarity-aligned
// to the current mean, a few rounds from the first shape), normalised to the
// eye line horizontal, `iod` between the outer eye corners, centroid at 0.
// Requires: at least one shape.
Shape generalised_procrustes_mean(const std::vector<Shape>& shapes, float iod);

// Mean point-to-point error normalised by the inter-ocular distance of truth.
float nme(const Shape& predicted, const Shape& truth);

cv::Rect2f bounding_box(const Shape& s);

// The mean distance of the inner points (17-67) of `fit` from `truth`'s over
// sqrt(w * h) of truth's box (the AFLW2000 protocol's unit). The jaw is left
// out: its convention differs between a 68-point fit and a 3D face's points,
// and between the frontal and the profile model on a turned face.
double inner_points_nme(const Shape& fit, const Shape& truth);

// True when every coordinate is finite.
bool is_finite(const Shape& s);

// The head's yaw estimated from the 2D points, in degrees, > 0 when the nose
// points towards the image's left: where the nose tip (30) lies between the
// extremes of the jaw outline (0-16) along the eye line, 0.5 -> 0 degrees,
// scaled by 66 degrees per unit. Fitted on the hand-annotated AFLW2000 dev
// faces (correlation -0.96 with their yaw; bench/landmarks/turned_heads.txt);
// saturates beyond about 60 degrees, where the jaw outline is the silhouette.
float estimated_yaw_deg(const Shape& s);

}  // namespace ft
