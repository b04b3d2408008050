// LandmarkTracker - the landmark stage of the per-frame loop: detector for
// (re)initialisation plus the SDM regressor in tracking mode.
//
// Represents: one face stream. With a face from the previous frame, the next
// frame starts from the reference shape similarity-aligned to that face and no
// detector runs (with two views when tracking, that fit is refined by the
// mirrored view too, on every frame); when the confidence drops below min_confidence the face is
// lost and the detector searches (first around the last box, then the frame);
// its boxes are fitted largest first in detection mode (one stage from the box,
// then the whole cascade from the reference aligned to it) and the first
// accepted fit is the face (fit_first_accepted below). Each
// frame that needs a detection searches at one roll, in the cycle upright,
// tilted one way, upright, tilted the other way: an upright head is found
// within two frames, a tilted one within four, and a frame without a face
// costs one search, as before the tilted search existed.
// Requires: a loaded model and detector (constructed by the caller).
// Promises: LandmarkResult.points are finite; when found is false they are
// zero, box and confidence too (the library never reports unmeasured values).
// residual_std_iod() is the per-landmark, per-axis residual standard deviation
// measured on held-out training faces, in inter-ocular distances: the
// measurement noise the 3D kernel can use.
// Thread safety: process()/reset() from one thread at a time.
#pragma once

#include <array>
#include <iterator>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "detect/face_detector.h"
#include "facetrack.h"
#include "landmarks/sdm_regressor.h"

namespace ft {

struct LandmarkResult {
  bool found = false;     // a face is tracked on this frame
  bool detected = false;  // the detector ran on this frame
  std::array<cv::Point2f, kShapePoints> points{};
  cv::Rect2f box;         // box of the points
  float confidence = 0.0f;
};

struct LandmarkTiming {
  double detect_ms = 0.0, landmarks_ms = 0.0;
};

class LandmarkTracker {
 public:
  // views_when_tracking: 1 = one cascade per tracked frame; 2 = also the mirrored view.
  LandmarkTracker(std::shared_ptr<const SdmModel> model, const DetectorOptions& detector, float min_confidence,
                  int views_when_tracking = 1);

  LandmarkResult process(const cv::Mat& gray, LandmarkTiming* timing = nullptr);
  void reset();  // forget the face: the next frame detects anew

  bool tracking() const { return previous_.has_value(); }
  const std::array<float, kShapePoints>& residual_std_iod() const { return model_->residual_std_iod; }
  const SdmModel& model() const { return *model_; }

 private:
  std::optional<FitResult> fit_accepted(const cv::Mat& gray, const Shape& start);

  std::shared_ptr<const SdmModel> model_;
  SdmRegressor regressor_;
  FaceDetector detector_;
  float min_confidence_;
  bool mirror_when_tracking_;
  std::optional<Shape> previous_;
  std::optional<cv::Rect> last_box_;
  int frames_without_face_ = 0;  // after a few, the last box says nothing any more
  // Where the next detection is in the cycle of rolls (upright first).
  int next_roll_ = 0;
};

// The head tilts detection mode searches at, in this order: upright, then the
// image turned each way by kTiltedSearchRad. The frontal cascade finds faces
// tilted up to about 15 degrees; with the turned searches 40 of the 92 held-out
// training faces it misses or rejects upright are found (docs/landmarks.md,
// "Tilted heads"; bench/landmarks/landmarks_tilted.sh).
constexpr float kTiltedSearchRad = 0.2617994f;  // 15 degrees
constexpr float kSearchRolls[] = {0.0f, kTiltedSearchRad, -kTiltedSearchRad};
constexpr int kSearchRollCount = static_cast<int>(std::size(kSearchRolls));

// The start shape for a detector box: the learned box -> shape mapping, turned
// by the box's roll about its centre.
Shape shape_in_face_box(const Shape& box_shape, const FaceBox& face);

// Detection mode, shared by the tracker and the landmark commands: fits the
// detector's boxes in order (largest first, at most max_candidates) and keeps
// the first fit the confidence classifier accepts, so a false positive bigger
// than the real face (or a fit that failed) is not reported as the face.
struct DetectionFit {
  std::optional<FitResult> accepted;
  int tried = 0;                   // boxes fitted
  int accepted_box = -1;           // index of the accepted fit's box
  std::optional<FitResult> first;  // the fit of the largest box, accepted or not
};
constexpr int kMaxDetectionCandidates = 3;

// How detection mode fits a box. lead_stages and model_lead:
// SdmRegressor::fit_restarted's (lead_stages 0: one cascade from the box, fit());
// mirror_stages > 0: the accepted fit is
// then refined by SdmRegressor::mirror_refine running that many of the last
// stages on the mirrored view. The defaults are the tracker's with one view.
struct BoxFitMode {
  int lead_stages = kDetectionLeadStages;
  bool model_lead = true;
  int mirror_stages = 0;
};

DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<FaceBox>& boxes,
                                float min_confidence, int max_candidates = kMaxDetectionCandidates,
                                const BoxFitMode& mode = {});
// The upright boxes of FaceDetector::detect().
DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<cv::Rect>& boxes,
                                float min_confidence, int max_candidates = kMaxDetectionCandidates,
                                const BoxFitMode& mode = {});

// One detection-mode search at one roll of kSearchRolls (0: the upright
// search, detect() or detect_near() with a hint) and the fit of its boxes.
struct DetectionSearch {
  std::vector<FaceBox> boxes;
  DetectionFit fit;
  double search_ms = 0.0;  // the detector's share of the call's time
};
DetectionSearch detect_and_fit(FaceDetector& detector, SdmRegressor& regressor, const cv::Mat& gray, float roll_rad,
                               const cv::Rect* hint, float min_confidence, const BoxFitMode& mode);

// The model's detector settings, with the cascade it was fitted with unless
// `override_path` names another one.
DetectorOptions detector_options_for(const SdmModel& model, const char* override_path, int min_face_px);

// The landmark stage as ft_create configures it: the model from
// config.landmark_model_path (NULL = the bundled landmarks68.ftlm), the
// detector from config.detector_path (NULL = the cascade the model was fitted
// with). Throws FT_ERR_NOT_FOUND / FT_ERR_BAD_MODEL with a message naming the file.
std::unique_ptr<LandmarkTracker> make_landmark_tracker(const ft_config& config);

}  // namespace ft
