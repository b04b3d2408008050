#include "landmarks/landmark_tracker.h"

#include <chrono>
#include <cmath>
#include <iterator>

#include "common/error.h"
#include "common/model_locator.h"

namespace ft {

namespace {

// Frames without a face after which the detector stops searching near the last box first.
constexpr int kFramesToForgetBox = 15;
// The rolls of the frames that need a detection, in turn (see the class comment).
constexpr float kTrackerRolls[] = {0.0f, kTiltedSearchRad, 0.0f, -kTiltedSearchRad};
constexpr int kTrackerRollCount = static_cast<int>(std::size(kTrackerRolls));

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

}  // namespace

DetectorOptions detector_options_for(const SdmModel& model, const char* override_path, int min_face_px) {
  DetectorOptions o;
  if (override_path != nullptr) {
    o.cascade_path = override_path;
  } else if (!model.detector_cascade.empty()) {
    o.cascade_path = cascade_path_for(model.detector_cascade);
  }
  o.min_face_px = min_face_px;
  return o;
}

std::unique_ptr<LandmarkTracker> make_landmark_tracker(const ft_config& config) {
  std::string path = locate_model(config.landmark_model_path, kDefaultLandmarkModel);
  if (path.empty()) {
    std::string dirs;
    for (const auto& d : model_search_dirs()) dirs += (dirs.empty() ? "" : ", ") + d;
    throw Error(FT_ERR_NOT_FOUND, format("landmark model %s not found (searched: %s); set "
                                         "ft_config.landmark_model_path or $FACETRACK_MODEL_DIR",
                                         kDefaultLandmarkModel, dirs.c_str()));
  }
  auto model = std::make_shared<const SdmModel>(load_model(path));
  return std::make_unique<LandmarkTracker>(
      model, detector_options_for(*model, config.detector_path, config.min_face_px), config.min_confidence,
      config.landmark_views);
}

Shape shape_in_face_box(const Shape& box_shape, const FaceBox& face) {
  Shape s = shape_in_box(box_shape, face.box);
  if (face.roll_rad == 0.0f) return s;
  const cv::Point2f centre(face.box.x + 0.5f * face.box.width, face.box.y + 0.5f * face.box.height);
  const float c = std::cos(face.roll_rad), sn = std::sin(face.roll_rad);
  for (auto& p : s) {
    const cv::Point2f q = p - centre;
    p = centre + cv::Point2f(c * q.x - sn * q.y, sn * q.x + c * q.y);
  }
  return s;
}

DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<FaceBox>& boxes,
                                float min_confidence, int max_candidates, const BoxFitMode& mode) {
  DetectionFit result;
  const Shape& box_shape = regressor.model().box_shape;
  for (const FaceBox& box : boxes) {
    if (result.tried >= max_candidates) break;
    FitResult fit = regressor.fit_restarted(gray, shape_in_face_box(box_shape, box), mode.lead_stages,
                                                mode.model_lead);
    ++result.tried;
    if (!result.first) result.first = fit;
    if (is_finite(fit.shape) && fit.confidence >= min_confidence) {
      result.accepted = mode.mirror_stages > 0 ? regressor.mirror_refine(gray, fit, mode.mirror_stages) : fit;
      result.accepted_box = result.tried - 1;
      break;
    }
  }
  return result;
}

namespace {

std::vector<FaceBox> upright(const std::vector<cv::Rect>& boxes) {
  std::vector<FaceBox> out;
  out.reserve(boxes.size());
  for (const cv::Rect& b : boxes) out.push_back({cv::Rect2f(b), 0.0f});
  return out;
}

}  // namespace

DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<cv::Rect>& boxes,
                                float min_confidence, int max_candidates, const BoxFitMode& mode) {
  return fit_first_accepted(regressor, gray, upright(boxes), min_confidence, max_candidates, mode);
}

DetectionSearch detect_and_fit(FaceDetector& detector, SdmRegressor& regressor, const cv::Mat& gray, float roll_rad,
                               const cv::Rect* hint, float min_confidence, const BoxFitMode& mode) {
  DetectionSearch out;
  const auto start = std::chrono::steady_clock::now();
  if (roll_rad == 0.0f)
    out.boxes = upright(hint != nullptr ? detector.detect_near(gray, *hint) : detector.detect(gray));
  else
    out.boxes = detector.detect_tilted(gray, roll_rad, hint);
  out.search_ms = ms_between(start, std::chrono::steady_clock::now());
  out.fit = fit_first_accepted(regressor, gray, out.boxes, min_confidence, kMaxDetectionCandidates, mode);
  return out;
}

LandmarkTracker::LandmarkTracker(std::shared_ptr<const SdmModel> model, const DetectorOptions& detector,
                                 float min_confidence, int views_when_tracking)
    : model_(model),
      regressor_(model),
      detector_(detector),
      min_confidence_(min_confidence),
      mirror_when_tracking_(views_when_tracking >= 2) {}

void LandmarkTracker::reset() {
  previous_.reset();
  last_box_.reset();
  frames_without_face_ = 0;
  next_roll_ = 0;
}

std::optional<FitResult> LandmarkTracker::fit_accepted(const cv::Mat& gray, const Shape& start) {
  FitResult fit = regressor_.fit(gray, start);
  if (!is_finite(fit.shape) || fit.confidence < min_confidence_) return std::nullopt;
  return fit;
}

LandmarkResult LandmarkTracker::process(const cv::Mat& gray, LandmarkTiming* timing) {
  LandmarkResult result;
  LandmarkTiming t;
  auto t0 = std::chrono::steady_clock::now();
  std::optional<FitResult> fit;
  if (previous_) {
    fit = fit_accepted(gray, aligned_reference(model_->frame, *previous_));
    if (fit && mirror_when_tracking_) fit = regressor_.mirror_refine(gray, *fit);
  }
  auto t1 = std::chrono::steady_clock::now();
  t.landmarks_ms = ms_between(t0, t1);
  if (!fit) {
    previous_.reset();
    result.detected = true;
    const float roll = kTrackerRolls[next_roll_];
    next_roll_ = (next_roll_ + 1) % kTrackerRollCount;
    BoxFitMode mode;
    if (mirror_when_tracking_) mode.mirror_stages = SdmRegressor::kAllStages;  // two views on every frame
    auto search =
        detect_and_fit(detector_, regressor_, gray, roll, last_box_ ? &*last_box_ : nullptr, min_confidence_, mode);
    t.detect_ms = search.search_ms;
    t.landmarks_ms += ms_between(t1, std::chrono::steady_clock::now()) - search.search_ms;
    fit = search.fit.accepted;
  }
  if (fit) {
    next_roll_ = 0;
    result.found = true;
    result.confidence = fit->confidence;
    result.points = fit->shape;
    result.box = bounding_box(fit->shape);
    previous_ = fit->shape;
    last_box_ = cv::Rect(result.box);
    frames_without_face_ = 0;
  } else if (++frames_without_face_ > kFramesToForgetBox) {
    last_box_.reset();
  }
  if (timing != nullptr) *timing = t;
  return result;
}

}  // namespace ft
