#include "landmarks/landmark_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>

#include <opencv2/imgproc.hpp>

#include "common/error.h"
#include "common/model_locator.h"
#include "landmarks/visibility.h"

namespace ft {

namespace {

// Frames without a face after which the detector stops searching near the last box first.
constexpr int kFramesToForgetBox = 15;
// The rolls of the frames that need a detection, in turn (see the class comment).
constexpr float kTrackerRolls[] = {0.0f, kTiltedSearchRad, 0.0f, -kTiltedSearchRad};
constexpr int kTrackerRollCount = static_cast<int>(std::size(kTrackerRolls));
// The same cycle with a profile model: a profile search after each upright one;
// with the CNN, the first on gray and the second on the frame's colour (one
// network per frame; the still pipeline's detect_cnn_gray_then_colour in two frames).
struct TrackerSearch {
  bool profile;
  float roll;
  bool colour = false;
  int frame_turn = 0;  // +1 / -1: the CNN on the frame turned by +- BoxFitMode::cnn_frame_roll_rad instead
};
constexpr TrackerSearch kTrackerSearches[] = {{false, 0.0f}, {true, 0.0f}, {false, kTiltedSearchRad},
                                              {false, 0.0f}, {true, 0.0f, true}, {false, -kTiltedSearchRad}};
constexpr int kTrackerSearchCount = static_cast<int>(std::size(kTrackerSearches));
// With the CNN, also the frame turned each way after each tilted entry, one side
// per entry (detect_cnn_frame_turned_by_and_fit), for a head on its side.
constexpr TrackerSearch kCnnTrackerSearches[] = {
    {false, 0.0f}, {true, 0.0f},       {false, kTiltedSearchRad},  {true, 0.0f, false, 1},
    {false, 0.0f}, {true, 0.0f, true}, {false, -kTiltedSearchRad}, {true, 0.0f, false, -1}};
constexpr int kCnnTrackerSearchCount = static_cast<int>(std::size(kCnnTrackerSearches));

// How the tracker's detection mode fits a box: with `mirror` (two views when
// tracking), the mirrored view on every stage as well.
BoxFitMode tracker_box_fit_mode(bool mirror) {
  BoxFitMode mode;
  if (mirror) mode.mirror_stages = SdmRegressor::kAllStages;
  return mode;
}

double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// A fit the landmark stage reports: finite points the confidence classifier accepts.
bool accepted(const FitResult& fit, float min_confidence) {
  return is_finite(fit.shape) && fit.confidence >= min_confidence;
}

// Detection mode's fit of a start in a view (fit_in_view): the model's
// detection lead or first stages, then the cascade again (SdmRegressor::fit_restarted).
FitResult fit_restarted_in_view(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray,
                                const Shape& start, const BoxFitMode& mode) {
  return fit_in_view(regressors, view, gray, start, [&](SdmRegressor& r, const cv::Mat& image, const Shape& s) {
    return r.fit_restarted(image, s, mode.lead_stages, mode.model_lead);
  });
}

// The better of a face's two profile fits (left and right views), if the
// classifier accepts it and it beats the other side by side_margin (a frontal
// face can give both sides a high confidence with the points far off).
std::optional<ViewedFit> better_profile_side(const FitResult& left, const FitResult& right, float min_confidence,
                                             float side_margin) {
  const bool left_wins = left.confidence >= right.confidence;
  const FitResult& best = left_wins ? left : right;
  const float other = left_wins ? right.confidence : left.confidence;
  if (!accepted(best, min_confidence) || best.confidence - other < side_margin) return std::nullopt;
  return ViewedFit{best, left_wins ? FaceView::kNoseLeft : FaceView::kNoseRight};
}

// A refused fit fitted again by up to `passes` tracking passes from its own
// shape: the start a CNN box gives a turned head is often far enough off that
// the cascade ends near the face but not on it, and a second cascade from there
// lands (bench/landmarks/turned_heads.txt, ninth round). With confirm_at >= 0, a
// fit the passes brought to the test counts only if one more pass keeps it at
// that confidence (eleventh round); otherwise the refused fit is returned.
FitResult refined_until_accepted(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, FitResult fit,
                                 float min_confidence, int passes, float confirm_at = -1.0f) {
  const FitResult refused = fit;
  int k = 0;
  for (; k < passes && is_finite(fit.shape) && !accepted(fit, min_confidence); ++k)
    fit = track_in_view(regressors, view, gray, fit.shape);
  if (k == 0 || confirm_at < 0.0f || !accepted(fit, min_confidence)) return fit;
  const FitResult next = track_in_view(regressors, view, gray, fit.shape);
  return accepted(next, confirm_at) ? fit : refused;
}

}  // namespace

FitResult refit_from_shape(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, const Shape& shape) {
  return fit_in_view(regressors, view, gray, shape, [](SdmRegressor& r, const cv::Mat& image, const Shape& last) {
    return r.fit_restarted(image, box_start_for(r.model(), last), kDetectionLeadStages, true);
  });
}

ViewedFit contest_frontal_fit(const ViewRegressors& regressors, const cv::Mat& gray, const ViewedFit& current,
                              float min_confidence, const BoxFitMode& mode) {
  if (!mode.profile_contest_margin || regressors.profile == nullptr || current.view != FaceView::kFrontal)
    return current;
  const FitResult left = refit_from_shape(regressors, FaceView::kNoseLeft, gray, current.fit.shape);
  const FitResult right = refit_from_shape(regressors, FaceView::kNoseRight, gray, current.fit.shape);
  const std::optional<ViewedFit> best = better_profile_side(left, right, min_confidence, mode.cnn_side_margin);
  if (!best || best->fit.confidence - current.fit.confidence < *mode.profile_contest_margin) return current;
  return *best;
}

bool is_nearer_other_face(const Shape& candidate, const Shape& current) {
  const cv::Rect2f a = bounding_box(candidate), b = bounding_box(current);
  const auto centre = [](const cv::Rect2f& r) { return cv::Point2f(r.x + 0.5f * r.width, r.y + 0.5f * r.height); };
  if (a.contains(centre(b)) || b.contains(centre(a))) return false;
  return a.area() >= kNearerFaceAreaRatio * b.area();
}

ViewedFit settle_detected_view(const ViewRegressors& regressors, const cv::Mat& gray, const ViewedFit& found,
                               float min_confidence, const BoxFitMode& mode, const ViewSwitch& rule) {
  const ViewedFit contested = contest_frontal_fit(regressors, gray, found, min_confidence, mode);
  return switch_view_if_turned(regressors, gray, contested, min_confidence, rule);
}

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

std::unique_ptr<LandmarkTracker> make_landmark_tracker(std::shared_ptr<const SdmModel> model, DetectorOptions detector,
                                                       std::shared_ptr<const SdmModel> profile, float min_confidence,
                                                       int landmark_views) {
  std::optional<CnnDetectorOptions> cnn;
  if (profile) {
    if (is_cnn_detector_name(profile->detector_cascade)) {
      const std::string cnn_path = locate_model(nullptr, kDefaultCnnDetectorModel);
      if (!cnn_path.empty()) cnn.emplace().model_path = cnn_path;
    } else {
      detector.profile_cascade_path = profile_cascade_path_for(*profile);
    }
    // Without its search (opencv-data without the profile cascade, or the CNN
    // detector's file not installed) the model is of no use.
    if (detector.profile_cascade_path.empty() && !cnn) profile.reset();
  }
  return std::make_unique<LandmarkTracker>(model, detector, min_confidence, landmark_views, profile,
                                           cnn ? &*cnn : nullptr);
}

std::unique_ptr<LandmarkTracker> make_landmark_tracker(const LandmarkStageConfig& config) {
  std::string path = locate_model(config.landmark_model_path, kDefaultLandmarkModel);
  if (path.empty()) {
    std::string dirs;
    for (const auto& d : model_search_dirs()) dirs += (dirs.empty() ? "" : ", ") + d;
    throw Error(Status::kNotFound, format("landmark model %s not found (searched: %s); set "
                                         "ft_config.landmark_model_path or $FACETRACK_MODEL_DIR",
                                         kDefaultLandmarkModel, dirs.c_str()));
  }
  auto model = std::make_shared<const SdmModel>(load_model(path));
  // The bundled profile model, where it is installed next to the frontal one,
  // found by the search its box mapping was fitted to: the CNN detector's or
  // the profile cascade's (bench/landmarks/turned_heads.txt, fourth round).
  std::shared_ptr<const SdmModel> profile;
  const std::string profile_path = locate_model(nullptr, kDefaultProfileModel);
  if (!profile_path.empty()) profile = std::make_shared<const SdmModel>(load_model(profile_path));
  return make_landmark_tracker(model, detector_options_for(*model, config.detector_path, config.min_face_px), profile,
                               config.min_confidence, config.landmark_views);
}

std::string profile_cascade_path_for(const SdmModel& profile) {
  if (is_cnn_detector_name(profile.detector_cascade)) return {};
  return cascade_path_for(profile.detector_cascade);
}

Shape rolled_in_box(const Shape& s, const cv::Rect2f& box, float roll_rad) {
  if (roll_rad == 0.0f) return s;
  const cv::Point2f centre(box.x + 0.5f * box.width, box.y + 0.5f * box.height);
  const float c = std::cos(roll_rad), sn = std::sin(roll_rad);
  Shape out = s;
  for (auto& p : out) {
    const cv::Point2f q = p - centre;
    p = centre + cv::Point2f(c * q.x - sn * q.y, sn * q.x + c * q.y);
  }
  return out;
}

Shape shape_in_face_box(const Shape& box_shape, const FaceBox& face) {
  return rolled_in_box(shape_in_box(box_shape, face.box), face.box, face.roll_rad);
}

DetectionFit fit_first_accepted(const ViewRegressors& regressors, const cv::Mat& gray,
                                const std::vector<FaceBox>& boxes, float min_confidence, int max_candidates,
                                const BoxFitMode& mode) {
  DetectionFit result;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const FaceBox& box = boxes[i];
    if (result.tried >= max_candidates) break;
    if (!regressors.has(box.view)) continue;
    FitResult fit = fit_restarted_in_view(regressors, box.view, gray, start_for_box(regressors, box), mode);
    ++result.tried;
    if (!result.first) result.first = fit;
    if (accepted(fit, min_confidence)) {
      const bool refine = mode.mirror_stages > 0 && box.view == FaceView::kFrontal;
      result.accepted = refine ? regressors.frontal->mirror_refine(gray, fit, mode.mirror_stages) : fit;
      result.accepted_box = static_cast<int>(i);
      result.view = box.view;
      break;
    }
  }
  return result;
}

DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<FaceBox>& boxes,
                                float min_confidence, int max_candidates, const BoxFitMode& mode) {
  return fit_first_accepted(ViewRegressors{&regressor, nullptr}, gray, boxes, min_confidence, max_candidates, mode);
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

DetectionSearch detect_profile_and_fit(FaceDetector& detector, const ViewRegressors& regressors, const cv::Mat& gray,
                                       const cv::Rect* hint, float min_confidence, const BoxFitMode& mode) {
  DetectionSearch out;
  if (regressors.profile == nullptr || !detector.has_profile()) return out;
  const auto start = std::chrono::steady_clock::now();
  out.boxes = detector.detect_profile(gray, hint);
  out.search_ms = ms_between(start, std::chrono::steady_clock::now());
  out.fit = fit_first_accepted(regressors, gray, out.boxes, min_confidence, kMaxDetectionCandidates, mode);
  return out;
}

namespace {

// A model whose box mapping was fitted to the CNN's boxes starts from it as
// from its own detector's box; any other from the box as the points' box. The
// start is turned by roll_rad about the box's centre (the CNN's box has no roll).
Shape start_for_cnn_box(const ViewRegressors& regressors, FaceView view, const cv::Rect2f& box, float roll_rad) {
  if (is_cnn_detector_name(regressors.of(view).model().detector_cascade))
    return start_for_box(regressors, FaceBox{box, roll_rad, view});
  return rolled_in_box(start_for_points_box(regressors, view, box), box, roll_rad);
}

FitResult fit_box_in_view(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray,
                          const cv::Rect2f& points_box, const BoxFitMode& mode, float roll_rad) {
  return fit_restarted_in_view(regressors, view, gray, start_for_cnn_box(regressors, view, points_box, roll_rad),
                               mode);
}

// Whether a fit of a CNN box keeps the box's size (BoxFitMode::cnn_min_fit_share).
bool keeps_box_size(const FitResult& fit, const cv::Rect2f& box, float min_share) {
  if (min_share <= 0.0f) return true;
  const cv::Rect2f points = bounding_box(fit.shape);
  return std::max(points.width, points.height) >= min_share * std::max(box.width, box.height);
}

// One CNN box's fits from starts turned by roll_rad: the frontal model's, then
// (if it is refused) the two profile sides' by the side rule. A fit that has
// shrunk off the box's size is refused like one under the bar.
DetectionFit fit_cnn_box_at_roll(const ViewRegressors& regressors, const cv::Mat& gray, const cv::Rect2f& points_box,
                                 float min_confidence, const BoxFitMode& mode, float roll_rad, DetectionFit tally) {
  const float frontal_bar = mode.cnn_frontal_confidence.value_or(min_confidence);
  const float profile_bar = mode.cnn_profile_confidence.value_or(min_confidence);
  // A pass-brought fit is confirmed at its own view's bar, or at what tracking
  // mode keeps on the next frame (that share of min_confidence, not of the bar).
  auto confirm_at = [&](float bar) {
    return mode.cnn_refine_confirm == RefineConfirm::kAtMinConfidence ? bar
           : mode.cnn_refine_confirm == RefineConfirm::kAtKeepShare    ? kKeepConfidenceShare * min_confidence
                                                                         : -1.0f;
  };
  auto fit_side = [&](FaceView view) {
    return refined_until_accepted(regressors, view, gray,
                                  fit_box_in_view(regressors, view, gray, points_box, mode, roll_rad), profile_bar,
                                  mode.cnn_refine_passes, confirm_at(profile_bar));
  };
  FitResult frontal = fit_box_in_view(regressors, FaceView::kFrontal, gray, points_box, mode, roll_rad);
  if (mode.cnn_refine_frontal)
    frontal = refined_until_accepted(regressors, FaceView::kFrontal, gray, frontal, frontal_bar,
                                     mode.cnn_refine_passes, confirm_at(frontal_bar));
  if (!tally.first) tally.first = frontal;
  if (accepted(frontal, frontal_bar) && keeps_box_size(frontal, points_box, mode.cnn_min_fit_share)) {
    tally.accepted = frontal;
    tally.view = FaceView::kFrontal;
    return tally;
  }
  if (regressors.profile == nullptr) return tally;
  const FitResult left = fit_side(FaceView::kNoseLeft);
  const FitResult right = fit_side(FaceView::kNoseRight);
  const std::optional<ViewedFit> best = better_profile_side(left, right, profile_bar, mode.cnn_side_margin);
  if (best && keeps_box_size(best->fit, points_box, mode.cnn_min_fit_share)) {
    tally.accepted = best->fit;
    tally.view = best->view;
  }
  return tally;
}

// A CNN box fitted upright, then (if every fit is refused and mode.cnn_roll_rad
// is set) from starts turned each way by it: the cascade follows a start's roll,
// and a tilted head is where the upright start most often fails
// (bench/landmarks/turned_heads.txt, fourteenth round).
// With mode.cnn_roll_best both rolls are fitted and the more confident accepted
// fit wins (seventeenth round); otherwise the first accepted one, +roll first.
DetectionFit fit_cnn_box(const ViewRegressors& regressors, const cv::Mat& gray, const cv::Rect2f& points_box,
                         float min_confidence, const BoxFitMode& mode, DetectionFit tally) {
  tally = fit_cnn_box_at_roll(regressors, gray, points_box, min_confidence, mode, 0.0f, tally);
  if (tally.accepted || mode.cnn_roll_rad == 0.0f) return tally;
  std::optional<DetectionFit> best;
  for (const float roll : {mode.cnn_roll_rad, -mode.cnn_roll_rad}) {
    const DetectionFit rolled = fit_cnn_box_at_roll(regressors, gray, points_box, min_confidence, mode, roll, tally);
    if (!rolled.accepted) continue;
    if (!mode.cnn_roll_best) return rolled;
    if (!best || rolled.accepted->confidence > best->accepted->confidence) best = rolled;
  }
  return best ? *best : tally;
}

// The largest CNN box's moved and scaled copies (BoxFitMode::cnn_shift_starts,
// cnn_scale_starts), in the order they are fitted.
std::vector<cv::Rect2f> moved_starts(const cv::Rect2f& box, const BoxFitMode& mode) {
  std::vector<cv::Rect2f> out;
  if (mode.cnn_shift_starts > 0.0f)
    for (const float side : {1.0f, -1.0f}) out.emplace_back(box.x + side * mode.cnn_shift_starts * box.width, box.y,
                                                            box.width, box.height);
  const cv::Point2f c(box.x + 0.5f * box.width, box.y + 0.5f * box.height);
  if (mode.cnn_scale_starts > 0.0f)
    for (const float k : {1.0f - mode.cnn_scale_starts, 1.0f + mode.cnn_scale_starts})
      out.emplace_back(c.x - 0.5f * k * box.width, c.y - 0.5f * k * box.height, k * box.width, k * box.height);
  return out;
}

}  // namespace

DetectionSearch detect_cnn_and_fit(CnnFaceDetector& detector, const ViewRegressors& regressors, const cv::Mat& gray,
                                   float min_confidence, const BoxFitMode& mode, const cv::Mat* colour) {
  DetectionSearch out;
  const auto start = std::chrono::steady_clock::now();
  out.boxes = largest_first(detector.detect(colour != nullptr && !colour->empty() ? *colour : gray));
  out.search_ms = ms_between(start, std::chrono::steady_clock::now());
  for (size_t i = 0; i < out.boxes.size() && out.fit.tried < kMaxDetectionCandidates; ++i) {
    ++out.fit.tried;
    out.fit = fit_cnn_box(regressors, gray, out.boxes[i].box, min_confidence, mode, out.fit);
    if (out.fit.accepted) {
      out.fit.accepted_box = static_cast<int>(i);
      out.boxes[i].view = out.fit.view;
      return out;
    }
  }
  if (out.boxes.empty()) return out;
  for (const cv::Rect2f& moved : moved_starts(out.boxes[0].box, mode)) {
    out.fit = fit_cnn_box_at_roll(regressors, gray, moved, min_confidence, mode, 0.0f, out.fit);
    if (out.fit.accepted) {
      out.fit.accepted_box = 0;
      out.boxes[0].view = out.fit.view;
      break;
    }
  }
  return out;
}

DetectionSearch detect_cnn_gray_then_colour(CnnFaceDetector& detector, const ViewRegressors& regressors,
                                            const cv::Mat& gray, const std::function<cv::Mat()>& colour,
                                            float min_confidence, const BoxFitMode& mode) {
  DetectionSearch search = detect_cnn_and_fit(detector, regressors, gray, min_confidence, mode);
  if (search.fit.accepted || !colour) return search;
  const cv::Mat bgr = colour();
  if (bgr.empty()) return search;
  DetectionSearch again = detect_cnn_and_fit(detector, regressors, gray, min_confidence, mode, &bgr);
  // The gray run's boxes and fits count too (after the colour ones, so
  // accepted_box still indexes the colour box it names).
  again.search_ms += search.search_ms;
  again.boxes.insert(again.boxes.end(), search.boxes.begin(), search.boxes.end());
  again.fit.tried += search.fit.tried;
  if (search.fit.first) again.fit.first = search.fit.first;
  return again;
}

namespace {

// A box found on a turned frame, in the unturned one: its centre taken back by
// the inverse turn `back` (2x3), its size kept; the turn itself goes to the
// start's roll.
cv::Rect2f box_turned_back(const cv::Rect2f& b, const cv::Mat& back) {
  std::vector<cv::Point2f> centre{{b.x + 0.5f * b.width, b.y + 0.5f * b.height}}, here;
  cv::transform(centre, here, back);
  return {here[0].x - 0.5f * b.width, here[0].y - 0.5f * b.height, b.width, b.height};
}

// One side of the turned-frame search: the CNN on the gray frame turned by
// roll_rad about its centre, each box fitted on the unturned frame. Adds its
// boxes, fits and time to `out`; true when a fit is accepted.
bool search_frame_turned_by(CnnFaceDetector& detector, const ViewRegressors& regressors, const cv::Mat& gray,
                            float min_confidence, const BoxFitMode& mode, float roll, DetectionSearch& out) {
  const cv::Point2f centre(0.5f * static_cast<float>(gray.cols - 1), 0.5f * static_cast<float>(gray.rows - 1));
  // OpenCV's positive angle turns the picture anticlockwise on screen, so a
  // head upright there is turned clockwise here: a positive roll in image
  // coordinates (y down), the sense rolled_in_box turns a start.
  const cv::Mat to_turned = cv::getRotationMatrix2D(centre, roll * 180.0 / M_PI, 1.0);
  cv::Mat turned, back;
  cv::warpAffine(gray, turned, to_turned, gray.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::invertAffineTransform(to_turned, back);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<FaceBox> boxes = largest_first(detector.detect(turned));
  out.search_ms += ms_between(start, std::chrono::steady_clock::now());
  for (size_t i = 0; i < boxes.size() && out.fit.tried < kMaxDetectionCandidates; ++i) {
    const cv::Rect2f box_here = box_turned_back(boxes[i].box, back);
    ++out.fit.tried;
    out.fit = fit_cnn_box_at_roll(regressors, gray, box_here, min_confidence, mode, roll, out.fit);
    out.boxes.push_back(FaceBox{box_here, roll, out.fit.accepted ? out.fit.view : FaceView::kFrontal});
    if (out.fit.accepted) {
      out.fit.accepted_box = static_cast<int>(out.boxes.size()) - 1;
      return true;
    }
  }
  return false;
}

}  // namespace

DetectionSearch detect_cnn_turned_frame_and_fit(CnnFaceDetector& detector, const ViewRegressors& regressors,
                                                const cv::Mat& gray, float min_confidence, const BoxFitMode& mode) {
  DetectionSearch out;
  if (mode.cnn_frame_roll_rad == 0.0f || gray.empty()) return out;
  for (const float roll : {mode.cnn_frame_roll_rad, -mode.cnn_frame_roll_rad})
    if (search_frame_turned_by(detector, regressors, gray, min_confidence, mode, roll, out)) break;
  return out;
}

DetectionSearch detect_cnn_frame_turned_by_and_fit(CnnFaceDetector& detector, const ViewRegressors& regressors,
                                                   const cv::Mat& gray, float min_confidence, const BoxFitMode& mode,
                                                   float roll_rad) {
  DetectionSearch out;
  if (roll_rad != 0.0f && !gray.empty()) search_frame_turned_by(detector, regressors, gray, min_confidence, mode, roll_rad, out);
  return out;
}

ViewedFit switch_view_if_turned(const ViewRegressors& regressors, const cv::Mat& gray, const ViewedFit& current,
                                float min_confidence, const ViewSwitch& rule) {
  if (regressors.profile == nullptr) return current;
  const float yaw = std::fabs(estimated_yaw_deg(current.fit.shape));
  FaceView next = current.view;
  if (current.view == FaceView::kFrontal && yaw >= rule.profile_from_deg)
    next = view_of_shape(current.fit.shape, rule.profile_from_deg);
  else if (current.view != FaceView::kFrontal && yaw < rule.frontal_below_deg)
    next = FaceView::kFrontal;
  if (next == current.view) return current;
  FitResult refit = track_in_view(regressors, next, gray, current.fit.shape);
  if (!accepted(refit, min_confidence)) return current;
  return {refit, next};
}

namespace {

// ViewSwitch::hand_back_contest_below_deg: the frontal model's fit of a tracked
// profile face near frontal, where it is accepted and more confident.
std::optional<ViewedFit> frontal_wins_hand_back(const ViewRegressors& regressors, const cv::Mat& gray,
                                                const ViewedFit& kept, float min_confidence, const ViewSwitch& rule) {
  if (regressors.profile == nullptr || kept.view == FaceView::kFrontal || rule.hand_back_contest_below_deg <= 0.0f ||
      std::fabs(estimated_yaw_deg(kept.fit.shape)) >= rule.hand_back_contest_below_deg)
    return std::nullopt;
  FitResult frontal = track_in_view(regressors, FaceView::kFrontal, gray, kept.fit.shape);
  if (!accepted(frontal, min_confidence) || frontal.confidence <= kept.fit.confidence) return std::nullopt;
  return ViewedFit{frontal, FaceView::kFrontal};
}

}  // namespace

std::optional<ViewedFit> track_and_hand_over(const ViewRegressors& all, const cv::Mat& gray,
                                             const ViewedFit& previous, float min_confidence, const TrackMode& mode,
                                             const ViewSwitch& rule) {
  const ViewRegressors regressors = all.for_tracking(previous.fit.shape, rule.near_profile_below_deg);
  FitResult fit = refined_until_accepted(regressors, previous.view, gray,
                                         track_in_view(regressors, previous.view, gray, previous.fit.shape,
                                                       mode.start_modes_for(previous.fit.shape, previous.view)),
                                         min_confidence, mode.refine_passes);
  if (!accepted(fit, min_confidence) && mode.refit) fit = refit_from_shape(regressors, previous.view, gray, previous.fit.shape);
  if (!accepted(fit, min_confidence)) return std::nullopt;
  if (mode.mirror && previous.view == FaceView::kFrontal) fit = regressors.frontal->mirror_refine(gray, fit);
  const ViewedFit kept{fit, previous.view};
  if (std::optional<ViewedFit> back = frontal_wins_hand_back(regressors, gray, kept, min_confidence, rule)) return back;
  ViewSwitch tracked = rule;
  if (rule.tracked_profile_from_deg > 0.0f) {
    tracked.profile_from_deg = rule.tracked_profile_from_deg;
    tracked.frontal_below_deg = rule.tracked_frontal_below_deg;
  }
  ViewedFit next = switch_view_if_turned(regressors, gray, kept, min_confidence, tracked);
  const bool turning_back = next.view == FaceView::kFrontal;
  if (next.view != kept.view && rule.tracked_max_disagreement > 0.0f && (rule.agree_turning_back || !turning_back) &&
      inner_points_nme(next.fit.shape, kept.fit.shape) > rule.tracked_max_disagreement)
    return kept;
  return next;
}

LandmarkTracker::LandmarkTracker(std::shared_ptr<const SdmModel> model, const DetectorOptions& detector,
                                 float min_confidence, int views_when_tracking,
                                 std::shared_ptr<const SdmModel> profile_model, const CnnDetectorOptions* cnn)
    : model_(model),
      regressor_(model),
      detector_(detector),
      min_confidence_(min_confidence),
      mirror_when_tracking_(views_when_tracking >= 2) {
  if (profile_model && (detector_.has_profile() || cnn != nullptr)) profile_regressor_.emplace(profile_model);
  if (cnn != nullptr) cnn_.emplace(*cnn);
}

void LandmarkTracker::set_near_profile_model(std::shared_ptr<const SdmModel> near_profile) {
  near_profile_regressor_.reset();
  if (near_profile) near_profile_regressor_.emplace(near_profile);
}

void LandmarkTracker::reset() {
  previous_.reset();
  last_box_.reset();
  frames_without_face_ = 0;
  next_search_ = 0;
  look_for_nearer_face_ = false;
}

// Tracking mode: the previous frame's view's model from the previous fit (a
// turned head near frontal: the near-profile model's), then the hand-over to
// the other view if the head has turned across it.
std::optional<ViewedFit> LandmarkTracker::track_accepted(const cv::Mat& gray, const ViewedFit& previous) {
  return track_and_hand_over(regressors(), gray, previous, kKeepConfidenceShare * min_confidence_,
                             TrackMode{mirror_when_tracking_, true, kRefinePasses, tracking_start_modes_,
                                       tracking_start_modes_below_deg_}, view_switch_);
}

// Detection mode: one search of the cycle (upright, turned, tilted one way,
// upright, turned, tilted the other way; the turned entries are the CNN
// detector's, on gray and then on colour, else the profile cascade's, and are
// left out without either search; with the CNN also the frame turned each way
// after the tilted entries), its boxes fitted in their views, then the view
// settled.
std::optional<ViewedFit> LandmarkTracker::detect_accepted(const cv::Mat& gray, LandmarkTiming& t,
                                                          std::chrono::steady_clock::time_point since,
                                                          const ColourSource& colour) {
  const bool profile = profile_regressor_.has_value() || cnn_.has_value();
  const int count = search_cycle_frames();
  const int entry = next_search_ % count;
  next_search_ = (entry + 1) % count;
  const TrackerSearch& step = cnn_ ? kCnnTrackerSearches[entry] : kTrackerSearches[entry % kTrackerSearchCount];
  const BoxFitMode mode = tracker_box_fit_mode(mirror_when_tracking_);
  const cv::Rect* hint = last_box_ ? &*last_box_ : nullptr;
  DetectionSearch search;
  if (step.frame_turn != 0) {
    search = detect_cnn_frame_turned_by_and_fit(*cnn_, regressors(), gray, min_confidence_, mode,
                                                static_cast<float>(step.frame_turn) * mode.cnn_frame_roll_rad);
  } else if (profile && step.profile && cnn_) {
    const cv::Mat bgr = step.colour && colour ? colour() : cv::Mat();
    search = detect_cnn_and_fit(*cnn_, regressors(), gray, min_confidence_, mode, bgr.empty() ? nullptr : &bgr);
  } else if (profile && step.profile) {
    search = detect_profile_and_fit(detector_, regressors(), gray, hint, min_confidence_, mode);
  } else {
    const float roll = profile ? step.roll : kTrackerRolls[entry];
    search = detect_and_fit(detector_, regressor_, gray, roll, hint, min_confidence_, mode);
  }
  t.detect_ms = search.search_ms;
  t.landmarks_ms += ms_between(since, std::chrono::steady_clock::now()) - search.search_ms;
  if (!search.fit.accepted) return std::nullopt;
  look_for_nearer_face_ = look_for_nearer_face_after_upright_ && cnn_.has_value() && !step.profile && step.frame_turn == 0;
  return settle_detected_view(regressors(), gray, {*search.fit.accepted, search.fit.view}, min_confidence_, mode,
                              view_switch_);
}

std::optional<ViewedFit> LandmarkTracker::nearer_face(const cv::Mat& gray, const ViewedFit& tracked,
                                                       LandmarkTiming& t) {
  const BoxFitMode mode = tracker_box_fit_mode(mirror_when_tracking_);
  const auto since = std::chrono::steady_clock::now();
  const DetectionSearch search = detect_cnn_and_fit(*cnn_, regressors(), gray, min_confidence_, mode);
  t.detect_ms += search.search_ms;
  t.landmarks_ms += ms_between(since, std::chrono::steady_clock::now()) - search.search_ms;
  if (!search.fit.accepted || !is_nearer_other_face(search.fit.accepted->shape, tracked.fit.shape)) return std::nullopt;
  return settle_detected_view(regressors(), gray, {*search.fit.accepted, search.fit.view}, min_confidence_, mode,
                              view_switch_);
}

int LandmarkTracker::search_cycle_frames() const {
  if (cnn_) return kCnnTrackerSearchCount;
  return profile_regressor_ ? kTrackerSearchCount : kTrackerRollCount;
}

LandmarkResult LandmarkTracker::process(const cv::Mat& gray, LandmarkTiming* timing, const ColourSource& colour) {
  LandmarkResult result;
  LandmarkTiming t;
  auto t0 = std::chrono::steady_clock::now();
  std::optional<ViewedFit> fit;
  if (previous_) fit = track_accepted(gray, *previous_);
  auto t1 = std::chrono::steady_clock::now();
  t.landmarks_ms = ms_between(t0, t1);
  if (fit && look_for_nearer_face_) {
    look_for_nearer_face_ = false;
    result.detected = true;
    if (std::optional<ViewedFit> nearer = nearer_face(gray, *fit, t)) {
      fit = nearer;
      result.new_face = result.other_face = true;
    }
  }
  if (!fit) {
    look_for_nearer_face_ = false;
    previous_.reset();
    result.detected = true;
    fit = detect_accepted(gray, t, t1, colour);
    result.new_face = fit.has_value();
  }
  if (fit) {
    next_search_ = 0;
    result.found = true;
    result.confidence = fit->fit.confidence;
    result.points = fit->fit.shape;
    result.box = bounding_box(fit->fit.shape);
    result.view = fit->view;
    result.visible = visible_landmarks(fit->fit.shape);
    previous_ = fit;
    last_box_ = cv::Rect(result.box);
    frames_without_face_ = 0;
  } else if (++frames_without_face_ > kFramesToForgetBox) {
    last_box_.reset();
  }
  if (timing != nullptr) *timing = t;
  return result;
}

}  // namespace ft
