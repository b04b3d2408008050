#include "landmarks/landmark_tracker.h"

#include <chrono>

#include "common/error.h"
#include "common/model_locator.h"

namespace ft {

namespace {

// Frames without a face after which the detector stops searching near the last box first.
constexpr int kFramesToForgetBox = 15;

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
      model, detector_options_for(*model, config.detector_path, config.min_face_px), config.min_confidence);
}

DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<cv::Rect>& boxes,
                                float min_confidence, int max_candidates, int mirror_stages) {
  DetectionFit result;
  const Shape& box_shape = regressor.model().box_shape;
  for (const cv::Rect& box : boxes) {
    if (result.tried >= max_candidates) break;
    FitResult fit = regressor.fit(gray, shape_in_box(box_shape, cv::Rect2f(box)));
    ++result.tried;
    if (!result.first) result.first = fit;
    if (is_finite(fit.shape) && fit.confidence >= min_confidence) {
      result.accepted = mirror_stages > 0 ? regressor.mirror_refine(gray, fit, mirror_stages) : fit;
      result.accepted_box = result.tried - 1;
      break;
    }
  }
  return result;
}

LandmarkTracker::LandmarkTracker(std::shared_ptr<const SdmModel> model, const DetectorOptions& detector,
                                 float min_confidence)
    : model_(model), regressor_(model), detector_(detector), min_confidence_(min_confidence) {}

void LandmarkTracker::reset() {
  previous_.reset();
  last_box_.reset();
  frames_without_face_ = 0;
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
  if (previous_) fit = fit_accepted(gray, aligned_reference(model_->frame, *previous_));
  auto t1 = std::chrono::steady_clock::now();
  t.landmarks_ms = ms_between(t0, t1);
  if (!fit) {
    previous_.reset();
    result.detected = true;
    std::vector<cv::Rect> faces = last_box_ ? detector_.detect_near(gray, *last_box_) : detector_.detect(gray);
    auto t2 = std::chrono::steady_clock::now();
    t.detect_ms = ms_between(t1, t2);
    // A (re)detection is rare and costs a detector pass already: the mirrored
    // view's second fit is worth its cost there (about 5% lower held-out error).
    fit = fit_first_accepted(regressor_, gray, faces, min_confidence_, kMaxDetectionCandidates, SdmRegressor::kAllStages).accepted;
    t.landmarks_ms += ms_between(t2, std::chrono::steady_clock::now());
  }
  if (fit) {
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
