// Helpers shared by the landmark subcommands (landmarks, bench-landmarks, eval-turns,
// turn-stills, eval-pose): loading the model and detector the same way the tracker does,
// the tracking start's options, a labelled face's fitted 3D points.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.h"
#include "cli/pose_labels.h"
#include "common/model_locator.h"
#include "landmarks/landmark_tracker.h"
#include "landmarks/turned_photo.h"

namespace ft::cli {

constexpr double kDefaultMinConfidence = 0.5;  // ft_config.min_confidence's default

// The frontal view's tracking start (TrackMode::start_modes, start_modes_below_deg) from
// --track-start-modes K and --track-start-below DEG (eval-pose, eval-turns); the tracker's
// defaults when not given.
struct TrackingStartArgs {
  int modes = kTrackingStartModes;
  float below_deg = kTrackingStartModesBelowDeg;
};
inline TrackingStartArgs tracking_start_from_args(const Args& args) {
  const long modes = args.get_int("--track-start-modes", kTrackingStartModes);
  const double below = args.get_double("--track-start-below", kTrackingStartModesBelowDeg);
  if (modes < 0 || modes > 136) throw UsageError("--track-start-modes must be 0..136");
  if (!(below >= 0 && below <= 90)) throw UsageError("--track-start-below must be 0..90");
  return {static_cast<int>(modes), static_cast<float>(below)};
}

// A labelled face's fitted 3D points (labels.csv's x, y, z) as turned_photo() takes them.
inline Points3d fitted_points(const PoseLabel& l) {
  Points3d p;
  for (int k = 0; k < kShapePoints; ++k)
    p[static_cast<size_t>(k)] = cv::Point3f(static_cast<float>(l.points(0, k)), static_cast<float>(l.points(1, k)),
                                            static_cast<float>(l.points(2, k)));
  return p;
}

inline std::shared_ptr<const SdmModel> load_landmark_model(const Args& args) {
  std::string given = args.get("--model");
  std::string path = locate_model(given.empty() ? nullptr : given.c_str(), kDefaultLandmarkModel);
  if (path.empty()) path = kDefaultLandmarkModel;  // load_model names it in the not-found message
  return std::make_shared<const SdmModel>(load_model(path));
}

// The profile model for turned heads: --profile-model PATH, else the bundled
// one if it is installed; --profile 0 (or no model found): none.
inline std::shared_ptr<const SdmModel> load_profile_model(const Args& args) {
  if (args.get_int("--profile", 1) == 0) return nullptr;
  std::string given = args.get("--profile-model");
  std::string path = locate_model(given.empty() ? nullptr : given.c_str(), kDefaultProfileModel);
  if (path.empty()) {
    if (!given.empty()) return std::make_shared<const SdmModel>(load_model(given));  // names it in the error
    return nullptr;
  }
  return std::make_shared<const SdmModel>(load_model(path));
}

// The model that tracks turned heads near frontal: --near-profile-model PATH
// (ViewSwitch::near_profile_below_deg); none without it.
inline std::shared_ptr<const SdmModel> load_near_profile_model(const Args& args) {
  const std::string given = args.get("--near-profile-model");
  if (given.empty()) return nullptr;
  return std::make_shared<const SdmModel>(load_model(given));
}

// The CNN face detector for turned heads: --cnn 0|1 (default `by_default`: the
// bundled face_detector_mnv3.onnx, if installed), --cnn-model PATH, --cnn-score S
// (its min_score, default 0.2). Null with --cnn 0 or when no model is found.
inline std::unique_ptr<CnnFaceDetector> cnn_detector_from_args(const Args& args, bool by_default) {
  if (args.get_int("--cnn", by_default ? 1 : 0) == 0) return nullptr;
  CnnDetectorOptions o;
  o.model_path = args.get("--cnn-model");
  o.min_score = static_cast<float>(args.get_double("--cnn-score", o.min_score));
  if (!(o.min_score >= 0.0f && o.min_score <= 1.0f)) throw UsageError("--cnn-score must be in 0..1");
  if (o.model_path.empty() && locate_model(nullptr, kDefaultCnnDetectorModel).empty()) return nullptr;
  return std::make_unique<CnnFaceDetector>(o);
}

// The options view_switch_from_args and load_near_profile_model read, added to a command's own (they take values).
inline std::vector<std::string> with_view_switch_flags(std::vector<std::string> flags) {
  flags.insert(flags.end(), {"--profile-from", "--frontal-below", "--hand-over-agreement", "--agreement-turning-back",
                             "--hand-back-contest", "--near-profile-below", "--near-profile-model",
                             "--tracked-profile-from", "--tracked-frontal-below"});
  return flags;
}

// The hand-over rule between the views: --profile-from DEG, --frontal-below DEG,
// --hand-over-agreement A (tracking mode's ViewSwitch::tracked_max_disagreement),
// --agreement-turning-back 0|1 (ViewSwitch::agree_turning_back), --hand-back-contest DEG
// (ViewSwitch::hand_back_contest_below_deg), --near-profile-below DEG
// (ViewSwitch::near_profile_below_deg; with --near-profile-model), --tracked-profile-from DEG
// --tracked-frontal-below DEG (ViewSwitch::tracked_profile_from_deg, tracked_frontal_below_deg).
inline ViewSwitch view_switch_from_args(const Args& args) {
  ViewSwitch rule;
  rule.profile_from_deg = static_cast<float>(args.get_double("--profile-from", rule.profile_from_deg));
  rule.frontal_below_deg = static_cast<float>(args.get_double("--frontal-below", rule.frontal_below_deg));
  if (!(rule.frontal_below_deg >= 0.0f && rule.frontal_below_deg <= rule.profile_from_deg))
    throw UsageError("--frontal-below must be in 0..--profile-from");
  rule.tracked_max_disagreement =
      static_cast<float>(args.get_double("--hand-over-agreement", rule.tracked_max_disagreement));
  if (!(rule.tracked_max_disagreement >= 0.0f && rule.tracked_max_disagreement <= 1.0f))
    throw UsageError("--hand-over-agreement must be in 0..1 (0 = off)");
  const long back = args.get_int("--agreement-turning-back", rule.agree_turning_back ? 1 : 0);
  if (back != 0 && back != 1) throw UsageError("--agreement-turning-back must be 0 or 1");
  rule.agree_turning_back = back == 1;
  rule.hand_back_contest_below_deg =
      static_cast<float>(args.get_double("--hand-back-contest", rule.hand_back_contest_below_deg));
  if (!(rule.hand_back_contest_below_deg >= 0.0f && rule.hand_back_contest_below_deg <= 90.0f))
    throw UsageError("--hand-back-contest must be in 0..90 degrees (0 = off)");
  rule.near_profile_below_deg =
      static_cast<float>(args.get_double("--near-profile-below", rule.near_profile_below_deg));
  if (!(rule.near_profile_below_deg >= 0.0f && rule.near_profile_below_deg <= 90.0f))
    throw UsageError("--near-profile-below must be in 0..90 degrees (0 = off)");
  rule.tracked_profile_from_deg =
      static_cast<float>(args.get_double("--tracked-profile-from", rule.tracked_profile_from_deg));
  rule.tracked_frontal_below_deg =
      static_cast<float>(args.get_double("--tracked-frontal-below", rule.tracked_frontal_below_deg));
  if (!(rule.tracked_profile_from_deg >= 0.0f && rule.tracked_profile_from_deg <= 90.0f))
    throw UsageError("--tracked-profile-from must be in 0..90 degrees (0 = off)");
  if (rule.tracked_profile_from_deg > 0.0f &&
      !(rule.tracked_frontal_below_deg >= 0.0f && rule.tracked_frontal_below_deg <= rule.tracked_profile_from_deg))
    throw UsageError("--tracked-frontal-below must be in 0..--tracked-profile-from");
  return rule;
}

inline DetectorOptions detector_from_args(const Args& args, const SdmModel& model) {
  std::string cascade = args.get("--detector");
  DetectorOptions o = detector_options_for(model, cascade.empty() ? nullptr : cascade.c_str(),
                                           static_cast<int>(args.get_int("--min-face", model.detector_min_face_px)));
  o.scale_step = args.get_double("--scale-step", o.scale_step);
  o.coarse_step = args.get_double("--coarse-step", o.coarse_step);
  o.profile_min_neighbors = static_cast<int>(args.get_int("--profile-neighbors", o.profile_min_neighbors));
  if (o.profile_min_neighbors < 1) throw UsageError("--profile-neighbors must be at least 1");
  o.profile_min_face_px = static_cast<int>(args.get_int("--profile-min-face", o.profile_min_face_px));
  o.profile_step = args.get_double("--profile-step", o.profile_step);
  if (o.profile_min_face_px < 0) throw UsageError("--profile-min-face must be >= 0 (0 = --min-face)");
  if (!(o.profile_step == 0.0 || (o.profile_step > 1.0 && o.profile_step < 2.0)))
    throw UsageError("--profile-step must be in (1, 2), or 0 for the upright search's two passes");
  return o;
}

// The confidence below which a fit is rejected: ft_config's default unless --min-confidence.
inline float min_confidence_from_args(const Args& args) {
  double c = args.get_double("--min-confidence", kDefaultMinConfidence);
  if (!(c >= 0.0 && c <= 1.0)) throw UsageError("--min-confidence must be in 0..1");
  return static_cast<float>(c);
}

// How detection mode fits a box: --lead-stages K (default the tracker's, 1; 0 =
// one cascade from the box), --model-lead 0|1 (default 1: the model's detection
// lead where it has one, else the cascade's first K stages), --mirror 0|1 (default 0: the tracker's with one
// view) and --mirror-stages K (at least 1; the mirrored view's last K stages).
inline BoxFitMode box_fit_mode_from_args(const Args& args) {
  BoxFitMode mode;
  long lead = args.get_int("--lead-stages", kDetectionLeadStages);
  if (lead < 0) throw UsageError("--lead-stages must be 0 or more");
  mode.lead_stages = static_cast<int>(std::min<long>(lead, SdmRegressor::kAllStages));
  mode.model_lead = args.get_int("--model-lead", 1) != 0;
  long k = args.get_int("--mirror-stages", SdmRegressor::kAllStages);
  if (k < 1) throw UsageError("--mirror-stages must be at least 1");
  if (args.get_int("--mirror", 0) != 0) mode.mirror_stages = static_cast<int>(std::min<long>(k, SdmRegressor::kAllStages));
  mode.cnn_side_margin = static_cast<float>(args.get_double("--cnn-side-margin", mode.cnn_side_margin));
  if (args.has("--profile-contest")) {
    const double m = args.get_double("--profile-contest", 0.0);
    if (m < 0.0) mode.profile_contest_margin.reset();  // no contest
    else if (m <= 1.0) mode.profile_contest_margin = static_cast<float>(m);
    else throw UsageError("--profile-contest must be at most 1 (negative: no contest)");
  }
  if (!(mode.cnn_side_margin >= 0.0f && mode.cnn_side_margin <= 1.0f)) throw UsageError("--cnn-side-margin must be in 0..1");
  const long passes = args.get_int("--cnn-refine", mode.cnn_refine_passes);
  if (passes < 0 || passes > 10) throw UsageError("--cnn-refine must be in 0..10");
  mode.cnn_refine_passes = static_cast<int>(passes);
  if (args.has("--cnn-refine-frontal")) mode.cnn_refine_frontal = args.get_int("--cnn-refine-frontal", 0) != 0;
  constexpr RefineConfirm kConfirms[] = {RefineConfirm::kNone, RefineConfirm::kAtKeepShare, RefineConfirm::kAtMinConfidence};
  const long confirm = args.get_int("--cnn-refine-confirm", static_cast<long>(mode.cnn_refine_confirm));
  if (confirm < 0 || confirm > 2) throw UsageError("--cnn-refine-confirm takes 0, 1 or 2");
  mode.cnn_refine_confirm = kConfirms[confirm];
  const double roll_deg = args.get_double("--cnn-roll", mode.cnn_roll_rad * 180.0 / M_PI);
  if (!(roll_deg >= 0.0 && roll_deg <= 90.0)) throw UsageError("--cnn-roll must be in 0..90 degrees");
  mode.cnn_roll_rad = static_cast<float>(roll_deg * M_PI / 180.0);
  mode.cnn_roll_best = args.get_int("--cnn-roll-best", mode.cnn_roll_best ? 1 : 0) != 0;
  for (auto [flag, bar] : {std::pair{"--cnn-frontal-confidence", &mode.cnn_frontal_confidence},
                           std::pair{"--cnn-profile-confidence", &mode.cnn_profile_confidence}}) {
    if (!args.has(flag)) continue;
    const double c = args.get_double(flag, 0.0);
    if (!(c > 0.0 && c <= 1.0)) throw UsageError(std::string(flag) + " must be in (0, 1]");
    *bar = static_cast<float>(c);
  }
  const double frame_roll_deg = args.get_double("--cnn-frame-roll", mode.cnn_frame_roll_rad * 180.0 / M_PI);
  if (!(frame_roll_deg >= 0.0 && frame_roll_deg <= 180.0)) throw UsageError("--cnn-frame-roll must be in 0..180 degrees");
  mode.cnn_frame_roll_rad = static_cast<float>(frame_roll_deg * M_PI / 180.0);
  mode.cnn_min_fit_share = static_cast<float>(args.get_double("--cnn-min-fit-share", mode.cnn_min_fit_share));
  if (!(mode.cnn_min_fit_share >= 0.0f && mode.cnn_min_fit_share <= 1.0f))
    throw UsageError("--cnn-min-fit-share must be in 0..1");
  for (auto [flag, share] : {std::pair{"--cnn-shift-starts", &mode.cnn_shift_starts},
                             std::pair{"--cnn-scale-starts", &mode.cnn_scale_starts}}) {
    *share = static_cast<float>(args.get_double(flag, *share));
    if (!(*share >= 0.0f && *share <= 0.5f)) throw UsageError(std::string(flag) + " must be in 0..0.5");
  }
  return mode;
}

// Whether detection mode also searches for tilted heads (--tilted 0|1, default 1).
inline bool tilted_from_args(const Args& args) { return args.get_int("--tilted", 1) != 0; }

// Detection mode on a still image: the searches of kSearchRolls in turn
// (upright, then tilted each way; only upright without `tilted`) until one
// gives an accepted fit. `fit.first` is the largest box's fit of the first
// search that found a box; `boxes` counts the boxes of every search run.
// With a profile regressor (`profile`, may be null) the profile search follows
// the upright one, and an accepted fit is handed over to the other view's model
// by `rule` (switch_view_if_turned), as the tracker does.
struct StillDetection {
  DetectionFit fit;
  FaceBox accepted_box;
  int boxes = 0;
};

// The searches for turned heads after the upright one: the CNN detector (may be
// null) and the profile cascade (with a profile model), in that order.
struct TurnedSearch {
  CnnFaceDetector* cnn = nullptr;
  bool haar_profile = true;
  // The image in BGR for the CNN (--cnn-colour 1|2), asked for only when the CNN
  // search needs it; empty (or giving an empty Mat): gray.
  std::function<cv::Mat()> colour;
  bool colour_after_gray = false;  // --cnn-colour 2: the CNN on gray first, on colour if that finds none
  // After the upright search found a face, the CNN on gray once more, and a
  // nearer other face it accepts is the face (is_nearer_other_face; the tracker's
  // set_look_for_nearer_face does the same on the next frame). --nearer-face 1; off by default.
  bool nearer_face = false;
};

// --nearer-face 0|1 (default 0): TurnedSearch::nearer_face, LandmarkTracker::set_look_for_nearer_face.
inline bool nearer_face_from_args(const Args& args) {
  const long on = args.get_int("--nearer-face", 0);
  if (on != 0 && on != 1) throw UsageError("--nearer-face takes 0 or 1");
  return on == 1;
}

inline StillDetection detect_still(FaceDetector& detector, SdmRegressor& regressor, const cv::Mat& gray, bool tilted,
                                   float min_confidence, const BoxFitMode& mode, SdmRegressor* profile = nullptr,
                                   const ViewSwitch& rule = {}, const TurnedSearch& turned = {}) {
  StillDetection out;
  const ViewRegressors regressors{&regressor, profile};
  auto take = [&](const DetectionSearch& search) {
    out.boxes += static_cast<int>(search.boxes.size());
    if (!out.fit.first) out.fit.first = search.fit.first;
    out.fit.tried += search.fit.tried;
    if (!search.fit.accepted) return false;
    out.fit.accepted = search.fit.accepted;
    out.fit.view = search.fit.view;
    out.accepted_box = search.boxes[static_cast<size_t>(search.fit.accepted_box)];
    return true;
  };
  // Upright (then the CNN for a nearer face), else the CNN detector, then profile (with a profile
  // model), then tilted each way.
  bool found = take(detect_and_fit(detector, regressor, gray, kSearchRolls[0], nullptr, min_confidence, mode));
  if (found && turned.cnn != nullptr && turned.nearer_face) {
    const DetectionSearch search = detect_cnn_and_fit(*turned.cnn, regressors, gray, min_confidence, mode);
    if (search.fit.accepted && is_nearer_other_face(search.fit.accepted->shape, out.fit.accepted->shape)) take(search);
  }
  if (!found && turned.cnn != nullptr) {
    if (turned.colour_after_gray) {
      found = take(detect_cnn_gray_then_colour(*turned.cnn, regressors, gray, turned.colour, min_confidence, mode));
    } else {
      const cv::Mat bgr = turned.colour ? turned.colour() : cv::Mat();
      found = take(detect_cnn_and_fit(*turned.cnn, regressors, gray, min_confidence, mode, bgr.empty() ? nullptr : &bgr));
    }
  }
  if (!found && profile != nullptr && turned.haar_profile)
    found = take(detect_profile_and_fit(detector, regressors, gray, nullptr, min_confidence, mode));
  for (int i = 1; !found && tilted && i < kSearchRollCount; ++i)
    found = take(detect_and_fit(detector, regressor, gray, kSearchRolls[i], nullptr, min_confidence, mode));
  if (!found && turned.cnn != nullptr)  // a head on its side: the CNN on the frame turned (off by default)
    found = take(detect_cnn_turned_frame_and_fit(*turned.cnn, regressors, gray, min_confidence, mode));
  if (found && profile != nullptr) {  // the CNN's fit is in its best view already; a frontal one may still hand over
    const ViewedFit now =
        settle_detected_view(regressors, gray, {*out.fit.accepted, out.fit.view}, min_confidence, mode, rule);
    out.fit.accepted = now.fit;
    out.fit.view = now.view;
  }
  return out;
}

}  // namespace ft::cli
