// Fitting a face in its view: the frontal model, or the profile model trained
// on faces turned one way (kProfileCascadeView), on the image or on the face
// region mirrored.
//
// Represents: the "view-specific cascades" of the landmark stage for turned
// heads (docs/landmarks.md, "Turned heads"): a face turned the way the profile
// model was trained for is fitted on the image as it is; one turned the other
// way is fitted on a left-right flipped copy of the region around it, and the
// points are mirrored back (with the 68-point left/right index map).
// Requires: a CV_8UC1 image; a finite start shape in the image's pixels.
// Promises: shapes in the image's pixels, in the iBUG order of the frame;
// FaceView::kFrontal fits exactly as SdmRegressor alone does.
// Thread safety: as SdmRegressor (one per thread).
#pragma once

#include <functional>

#include <opencv2/core.hpp>

#include "detect/face_detector.h"
#include "landmarks/sdm_regressor.h"

namespace ft {

// The region around a shape flipped left-right, and the maps of shapes and
// boxes between the image's pixels and the flipped copy's.
class FlippedRegion {
 public:
  // The bounding box of `around` grown by `grow` of its size on each side, clipped to the image.
  FlippedRegion(const cv::Mat& gray, const cv::Rect2f& around, float grow = 0.6f);
  const cv::Mat& image() const { return flipped_; }
  Shape into(const Shape& s) const;  // image pixels -> flipped copy
  Shape back(const Shape& s) const;  // flipped copy -> image pixels
  cv::Rect2f into(const cv::Rect2f& box) const;

 private:
  cv::Rect region_;
  cv::Mat flipped_;
};

// Which view a shape shows, by its estimated yaw (estimated_yaw_deg): a profile
// view beyond `profile_from_deg`, frontal otherwise.
FaceView view_of_shape(const Shape& s, float profile_from_deg);

// The frontal regressor and, optionally, the profile one (null: turned heads
// are fitted by the frontal model only) and the near-profile one, which tracks
// a turned head near frontal in the profile's place (ViewSwitch::near_profile_below_deg).
struct ViewRegressors {
  SdmRegressor* frontal = nullptr;
  SdmRegressor* profile = nullptr;
  SdmRegressor* near_profile = nullptr;
  // These regressors with the near-profile one in the profile's place when the
  // shape's estimated |yaw| is below near_below_deg (and it and a profile one exist).
  ViewRegressors for_tracking(const Shape& previous, float near_below_deg) const;
  bool has(FaceView v) const { return v == FaceView::kFrontal ? frontal != nullptr : profile != nullptr; }
  SdmRegressor& of(FaceView v) const { return v == FaceView::kFrontal ? *frontal : *profile; }
};

// Runs `fit(image, start)` of the view's regressor (requires regressors.has(view))
// on the image or, for the view the profile model was not trained on, on the
// flipped region around `start`, and maps the result back.
using ViewFitFn = std::function<FitResult(SdmRegressor&, const cv::Mat&, const Shape&)>;
FitResult fit_in_view(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, const Shape& start,
                      const ViewFitFn& fit);

// The start shape for a detector box in its view: the view's model's box ->
// shape mapping (for the mirrored profile view: mirrored).
Shape start_for_box(const ViewRegressors& regressors, const FaceBox& box);

// The start shape for a box that frames the 68 points themselves (a
// CnnFaceDetector box, not a cascade's): the view's model's start shape scaled
// so that its points span the box's width, centred on the box.
Shape start_for_points_box(const ViewRegressors& regressors, FaceView view, const cv::Rect2f& points_box);

// A tracking-mode start for `model`: its reference shape similarity-aligned to
// `previous`, plus (start_modes > 0) previous's deviation from the shape prior's
// mean along the prior's start_modes largest modes, so that the head's turn and
// nod carry over from frame to frame while the rest is fitted anew (an option,
// off by default: bench/kernel/pose_cv.txt, twenty-eighth round). A model
// without a prior gives the aligned reference.
Shape tracking_start(const SdmModel& model, const Shape& previous, int start_modes = 0);

// A tracking-mode fit in a view from tracking_start(view's model, previous, start_modes).
FitResult track_in_view(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, const Shape& previous,
                        int start_modes = 0);

}  // namespace ft
