#include "landmarks/view_fit.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "landmarks/landmark_tracker.h"
#include "landmarks/shape_prior.h"

namespace ft {

FlippedRegion::FlippedRegion(const cv::Mat& gray, const cv::Rect2f& around, float grow) {
  const float gx = grow * around.width, gy = grow * around.height;
  const cv::Rect grown(static_cast<int>(std::floor(around.x - gx)), static_cast<int>(std::floor(around.y - gy)),
                       static_cast<int>(std::ceil(around.width + 2 * gx)) + 1,
                       static_cast<int>(std::ceil(around.height + 2 * gy)) + 1);
  region_ = grown & cv::Rect(0, 0, gray.cols, gray.rows);
  if (region_.empty()) region_ = cv::Rect(0, 0, gray.cols, gray.rows);
  cv::flip(gray(region_), flipped_, 1);
}

Shape FlippedRegion::into(const Shape& s) const {
  Shape local = s;
  for (auto& p : local) p -= cv::Point2f(static_cast<float>(region_.x), static_cast<float>(region_.y));
  return mirror_shape(local, region_.width);
}

Shape FlippedRegion::back(const Shape& s) const {
  Shape out = mirror_shape(s, region_.width);
  for (auto& p : out) p += cv::Point2f(static_cast<float>(region_.x), static_cast<float>(region_.y));
  return out;
}

cv::Rect2f FlippedRegion::into(const cv::Rect2f& box) const {
  const float x = box.x - static_cast<float>(region_.x);
  return {static_cast<float>(region_.width) - x - box.width, box.y - static_cast<float>(region_.y), box.width,
          box.height};
}

ViewRegressors ViewRegressors::for_tracking(const Shape& previous, float near_below_deg) const {
  ViewRegressors r = *this;
  if (profile != nullptr && near_profile != nullptr && std::fabs(estimated_yaw_deg(previous)) < near_below_deg)
    r.profile = near_profile;
  return r;
}

FaceView view_of_shape(const Shape& s, float profile_from_deg) {
  const float yaw = estimated_yaw_deg(s);
  if (std::fabs(yaw) < profile_from_deg) return FaceView::kFrontal;
  return yaw > 0.0f ? FaceView::kNoseLeft : FaceView::kNoseRight;
}

namespace {

bool flipped_view(FaceView v) { return v != FaceView::kFrontal && v != kProfileCascadeView; }

}  // namespace

FitResult fit_in_view(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, const Shape& start,
                      const ViewFitFn& fit) {
  SdmRegressor& regressor = regressors.of(view);
  if (!flipped_view(view)) return fit(regressor, gray, start);
  const FlippedRegion region(gray, bounding_box(start));
  FitResult r = fit(regressor, region.image(), region.into(start));
  r.shape = region.back(r.shape);
  r.cascade_shape = region.back(r.cascade_shape);
  return r;
}

Shape start_for_box(const ViewRegressors& regressors, const FaceBox& box) {
  const Shape& box_shape = regressors.of(box.view).model().box_shape;
  if (!flipped_view(box.view)) return shape_in_face_box(box_shape, box);
  // The mapping was fitted on faces of the other view: place it in the box
  // mirrored about its own centre, i.e. mirror the shape within the box.
  // mirror_shape(s, 0) maps x to -1 - x; shifted by 2 box.x + width it maps
  // the box's pixel centres onto each other.
  Shape s = mirror_shape(shape_in_face_box(box_shape, box), 0);
  const float shift = 2.0f * box.box.x + box.box.width;
  for (auto& p : s) p.x += shift;
  return s;
}

Shape start_for_points_box(const ViewRegressors& regressors, FaceView view, const cv::Rect2f& points_box) {
  const Shape& box_shape = regressors.of(view).model().box_shape;
  const cv::Rect2f span = bounding_box(box_shape);  // in detector-box widths
  const float width = points_box.width / std::max(span.width, 1e-3f);
  const cv::Point2f centre(points_box.x + 0.5f * points_box.width, points_box.y + 0.5f * points_box.height);
  const cv::Point2f span_centre(span.x + 0.5f * span.width, span.y + 0.5f * span.height);
  const cv::Rect2f box(centre.x - width * span_centre.x, centre.y - width * span_centre.y, width, width);
  Shape s = shape_in_box(box_shape, box);
  if (!flipped_view(view)) return s;
  // The model's shape faces the other way: mirror it about the box's centre
  // (mirror_shape(s, 0) maps x to -1 - x and swaps left and right points).
  s = mirror_shape(s, 0);
  for (auto& p : s) p.x += 2.0f * centre.x + 1.0f;
  return s;
}

Shape tracking_start(const SdmModel& model, const Shape& previous, int start_modes) {
  Shape start = aligned_reference(model.frame, previous);
  if (start_modes <= 0) return start;
  const Shape offset = model.shape_prior.largest_modes_offset(previous, start_modes);
  for (int i = 0; i < kShapePoints; ++i) start[static_cast<size_t>(i)] += offset[static_cast<size_t>(i)];
  return start;
}

FitResult track_in_view(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, const Shape& previous,
                        int start_modes) {
  return fit_in_view(regressors, view, gray, previous, [start_modes](SdmRegressor& r, const cv::Mat& image, const Shape& prev) {
    return r.fit(image, tracking_start(r.model(), prev, start_modes));
  });
}

}  // namespace ft
