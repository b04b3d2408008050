// LandmarkTracker - the landmark stage of the per-frame loop: detector for
// (re)initialisation plus the SDM regressor in tracking mode.
//
// Represents: one face stream. With a face from the previous frame, the next
// frame starts from the reference shape similarity-aligned to that face and no
// detector runs (with two views when tracking, that fit is refined by the
// mirrored view too, on every frame); a refused fit is fitted again as
// detection mode does, and when the confidence stays below kKeepConfidenceShare
// x min_confidence (a new face needs min_confidence) the face is
// lost and the detector searches (first around the last box, then the frame);
// its boxes are fitted largest first in detection mode (one stage from the box,
// then the whole cascade from the reference aligned to it) and the first
// accepted fit is the face (fit_first_accepted below). Each
// frame that needs a detection searches at one roll, in the cycle upright,
// tilted one way, upright, tilted the other way: an upright head is found
// within two frames, a tilted one within four, and a frame without a face
// costs one search, as before the tilted search existed. With a profile model
// (turned heads, view_fit.h) the cycle has a profile search after each upright
// one (upright, profile, tilted, upright, profile, tilted: a turned head is
// found within two frames); a profile box is fitted by the profile model in its
// view, the tracked face keeps the model of its view from frame to frame, and
// hands over to the other model when its estimated yaw crosses the thresholds
// of ViewSwitch (switch_view_if_turned). With the CNN detector the turned-head
// search is the CNN's (detect_cnn_and_fit), with or without a profile model:
// the first of its two entries runs it on gray, the second on the frame's
// colour (gray again for a frame without colour), so that a frame runs at most
// one network; the still commands run both in one search
// (detect_cnn_gray_then_colour). The CNN's cycle has two more entries, after
// each tilted one: the CNN on the frame turned by +60 degrees, then by -60
// (detect_cnn_frame_turned_by_and_fit), for a head on its side, which the
// network gives no box upright (8 frames; search_cycle_frames). With
// set_look_for_nearer_face (off by default), a face found by an upright search
// is tracked, and on the next frame the CNN searches once more: a nearer other
// face it accepts (is_nearer_other_face) is tracked instead. LandmarkResult.visible
// marks the points the turned head hides (visibility.h).
// Requires: a loaded model and detector (constructed by the caller).
// Promises: LandmarkResult.points are finite; when found is false they are
// zero, box and confidence too (the library never reports unmeasured values).
// residual_std_iod() is the per-landmark, per-axis residual standard deviation
// measured on held-out training faces, in inter-ocular distances: the
// measurement noise the 3D kernel can use.
// Thread safety: process()/reset() from one thread at a time.
#pragma once

#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <iterator>
#include <memory>
#include <optional>

#include <opencv2/core.hpp>

#include "detect/cnn_face_detector.h"
#include "detect/face_detector.h"
#include "landmarks/sdm_regressor.h"
#include "landmarks/view_fit.h"

namespace ft {

// How many of the shape prior's largest modes the frontal view's tracking start
// keeps from the previous shape (TrackMode::start_modes, tracking_start): 0, the
// aligned mean shape. Two modes read near-frontal pitch better (AFLW2000 dev
// folds: 3.55 against 3.70) but the kernel's yaw jumps more on a turning head
// (eval-turns: 12 steps over 10 degrees at a change of view against 10, 11
// elsewhere against 8), so it is not the default (bench/kernel/pose_cv.txt,
// twenty-eighth and twenty-ninth rounds). Kept only below 20 degrees of yaw, two
// modes still read 3.56 but drift frontal 300-W fits over 10 tracked frames
// (+0.074 points; thirtieth round).
constexpr int kTrackingStartModes = 0;
// The previous fit's |estimated yaw| below which those modes are kept (TrackMode::
// start_modes_below_deg; 0 = at any yaw): kept only well short of the change of
// view, so a turning face reaches the hand-over from the aligned mean shape as
// today (bench/kernel/pose_cv.txt, thirtieth round).
constexpr float kTrackingStartModesBelowDeg = 0.0f;

struct LandmarkResult {
  bool found = false;     // a face is tracked on this frame
  bool detected = false;  // the detector ran on this frame
  // The face is not the one tracked on the previous frame: the detector found it
  // while none was tracked, or it is a nearer face taken instead (is_nearer_other_face).
  bool new_face = false;
  // The face is another person than the one tracked on the previous frame (a
  // nearer face taken instead): the 3D kernel starts its pose over. A face the
  // detector finds again on the frame tracking lost it is taken for the same one.
  bool other_face = false;
  std::array<cv::Point2f, kShapePoints> points{};
  cv::Rect2f box;         // box of the points
  float confidence = 0.0f;
  FaceView view = FaceView::kFrontal;  // which model fitted the points (view_fit.h)
  std::array<uint8_t, kShapePoints> visible{};  // 1 = not hidden by the turned head (visibility.h); 0 when !found
};

struct LandmarkTiming {
  double detect_ms = 0.0, landmarks_ms = 0.0;
};

// The hand-over between the views (docs/landmarks.md, "Turned heads"): a
// frontal fit whose estimated yaw (estimated_yaw_deg) reaches profile_from_deg
// is fitted again by the profile model from its shape, a profile fit whose
// estimated yaw is below frontal_below_deg by the frontal model; the new fit
// replaces the old one if it is accepted. Without a profile model nothing changes.
// The defaults were chosen on two folds of the AFLW2000 dev half
// (bench/landmarks/turned_heads.txt: candidate C; at 40 or 55 degrees a frontal
// fit is never handed over, since its estimated yaw stays lower).
//
// tracked_max_disagreement (0 = off; 0.03 chosen on the two folds, the
// thirty-second round's AG03): in tracking mode the new view's fit
// replaces the current one only when their inner points agree, the mean
// distance (inner_points_nme) at most this share of sqrt(w * h) of the current
// fit's box; otherwise the face stays in its view and the hand-over is tried
// again on the next frame. The two models read a turned face differently, and
// a hand-over between disagreeing fits is a jump in the reported pose
// (bench/landmarks/turned_heads.txt, thirty-second round). Detection mode is
// not held back: a new face has no previous output to jump from.
// agree_turning_back false asks the agreement only of a turn away from
// frontal: a hand-back to frontal takes the frontal refit whenever it is
// accepted (turned_heads.txt, thirty-sixth round: held back, a profile fit
// that has gone poor near frontal was lost and re-detected instead).
struct ViewSwitch {
  float profile_from_deg = 30.0f;
  float frontal_below_deg = 20.0f;
  float tracked_max_disagreement = 0.03f;
  bool agree_turning_back = true;
  // > 0: a tracked face in a profile view whose fit's estimated |yaw| is below
  // this is also refitted by the frontal model, and handed back when that fit
  // is accepted and more confident (thirty-seventh round; 0 = off).
  float hand_back_contest_below_deg = 0.0f;
  // > 0, with a near-profile model (LandmarkTracker::set_near_profile_model):
  // tracking mode fits the profile view with that model wherever the previous
  // fit's estimated |yaw| is below this, and with the profile model beyond it.
  // The profile model, trained on faces from 25 degrees, reads a face turning
  // back through 10-30 degrees as turned 25-45 and fits it poorly until it is
  // lost (turned_heads.txt, thirty-sixth round); one trained from 10 degrees
  // reads it right but fits the far profiles worse (thirty-ninth round), so
  // each tracks where it is good (forty-second round; 0 = off).
  float near_profile_below_deg = 0.0f;
  // > 0: tracking mode changes to a profile view from this estimated |yaw|, and
  // back below tracked_frontal_below_deg, while detection mode keeps
  // profile_from_deg / frontal_below_deg: an earlier change fits turning faces
  // better, but on stills it hands frontal-annotated faces at 20-30 degrees to
  // the profile model (turned_heads.txt, forty-fifth and forty-sixth rounds; 0 = off).
  float tracked_profile_from_deg = 0.0f;
  float tracked_frontal_below_deg = 0.0f;
};
// A fit and the view (model) that made it.
struct ViewedFit {
  FitResult fit;
  FaceView view = FaceView::kFrontal;
};

class LandmarkTracker {
 public:
  // views_when_tracking: 1 = one cascade per tracked frame; 2 = also the mirrored view.
  // profile_model (may be null): the model for turned heads (FaceView), found
  // by the detector's profile search (detector.profile_cascade_path) and
  // handed over to by switch_view_if_turned.
  // cnn (may be null): the CNN face detector's options; with it, the turned-head
  // entries of the search cycle run detect_cnn_and_fit instead of the profile
  // cascade (13 ms against 94 on a 640x480 frame). make_landmark_tracker passes
  // the bundled one when the profile model's box mapping was fitted to it.
  LandmarkTracker(std::shared_ptr<const SdmModel> model, const DetectorOptions& detector, float min_confidence,
                  int views_when_tracking = 1, std::shared_ptr<const SdmModel> profile_model = nullptr,
                  const CnnDetectorOptions* cnn = nullptr);

  // colour (may be empty): gives the frame in BGR (an empty Mat when it has no
  // colour); called only by the colour entry of the search cycle
  // (bench/landmarks/turned_heads.txt, twentieth round).
  using ColourSource = std::function<cv::Mat()>;
  LandmarkResult process(const cv::Mat& gray, LandmarkTiming* timing = nullptr, const ColourSource& colour = {});
  void reset();  // forget the face: the next frame detects anew

  bool tracking() const { return previous_.has_value(); }
  const std::array<float, kShapePoints>& residual_std_iod() const { return model_->residual_std_iod; }
  const SdmModel& model() const { return *model_; }
  // The view of the face tracked (kFrontal when none).
  FaceView view() const { return previous_ ? previous_->view : FaceView::kFrontal; }
  // The frames of the search cycle while no face is tracked: 4 upright and
  // tilted, 6 with a profile model's search, 8 with the CNN's (its turned-frame
  // entries too); a face any of them finds is found within that many frames.
  int search_cycle_frames() const;
  // The hand-over rule between the views (default ViewSwitch{}).
  void set_view_switch(const ViewSwitch& rule) { view_switch_ = rule; }
  // For evaluations: TrackMode::start_modes and start_modes_below_deg of the
  // frontal view's tracking (default kTrackingStartModes, kTrackingStartModesBelowDeg).
  void set_tracking_start_modes(int modes, float below_deg = kTrackingStartModesBelowDeg) {
    tracking_start_modes_ = modes;
    tracking_start_modes_below_deg_ = below_deg;
  }
  // After an upright search finds a face, one CNN search on the next frame for a
  // nearer other face (is_nearer_other_face), which is then the face; needs the
  // CNN. Off by default: it did not meet its shipping rule (bench/landmarks/
  // turned_heads.txt, sixty-first round).
  void set_look_for_nearer_face(bool on) { look_for_nearer_face_after_upright_ = on; }
  // The model that tracks turned heads near frontal (ViewSwitch::near_profile_below_deg;
  // null: none). It must be a one-view model of the profile model's view.
  void set_near_profile_model(std::shared_ptr<const SdmModel> near_profile);

 private:
  std::optional<ViewedFit> track_accepted(const cv::Mat& gray, const ViewedFit& previous);
  std::optional<ViewedFit> detect_accepted(const cv::Mat& gray, LandmarkTiming& t,
                                           std::chrono::steady_clock::time_point since, const ColourSource& colour);
  // The CNN search after an upright acquisition: the nearer other face it accepts, if any.
  std::optional<ViewedFit> nearer_face(const cv::Mat& gray, const ViewedFit& tracked, LandmarkTiming& t);
  ViewRegressors regressors() {
    return {&regressor_, profile_regressor_ ? &*profile_regressor_ : nullptr,
            near_profile_regressor_ ? &*near_profile_regressor_ : nullptr};
  }

  std::shared_ptr<const SdmModel> model_;
  SdmRegressor regressor_;
  std::optional<SdmRegressor> profile_regressor_;
  std::optional<SdmRegressor> near_profile_regressor_;
  FaceDetector detector_;
  std::optional<CnnFaceDetector> cnn_;
  float min_confidence_;
  bool mirror_when_tracking_;
  ViewSwitch view_switch_;
  int tracking_start_modes_ = kTrackingStartModes;
  float tracking_start_modes_below_deg_ = kTrackingStartModesBelowDeg;
  std::optional<ViewedFit> previous_;  // the last frame's fit and view, while a face is tracked
  std::optional<cv::Rect> last_box_;
  int frames_without_face_ = 0;  // after a few, the last box says nothing any more
  // Where the next detection is in the cycle of rolls (upright first).
  int next_search_ = 0;
  bool look_for_nearer_face_after_upright_ = false;
  // Set when an upright search found the face (with the option): the next frame looks for a nearer one.
  bool look_for_nearer_face_ = false;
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
// s turned by roll_rad about box's centre.
Shape rolled_in_box(const Shape& s, const cv::Rect2f& box, float roll_rad);

// Detection mode, shared by the tracker and the landmark commands: fits the
// detector's boxes in order (largest first, at most max_candidates) and keeps
// the first fit the confidence classifier accepts, so a false positive bigger
// than the real face (or a fit that failed) is not reported as the face.
struct DetectionFit {
  std::optional<FitResult> accepted;
  FaceView view = FaceView::kFrontal;  // the view (model) of the accepted fit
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
// A CNN box is fitted by the frontal model first; if that fit is refused, by
// the profile model in both views. A profile fit is taken only if it is
// accepted and its confidence beats the other side's by kCnnSideMargin: a
// frontal face the frontal model refuses can give both sides a high confidence
// with the points far off. 0.5 was chosen for a classifier whose scores sat near
// 0 or 1 (bench/landmarks/turned_heads.txt, third round); with the bundled
// profile model's smoother one (ridge 10) 0.1 finds 2 more of 139 faces beyond
// 60 degrees and keeps the other figures (sixth round; 0 holds fewer faces).
constexpr float kCnnSideMargin = 0.1f;

// BoxFitMode::cnn_roll_rad's default, 30 degrees: the CNN's box has no roll, and
// a tilted head is where an upright start fails most (of the faces the upright
// fits missed, 63 of 112 have a roll label beyond 25 degrees). Turning a refused
// box's starts by 30 degrees each way found 0.8 / 3.5 / 5.1 points more of the
// held-out faces by |yaw| 0-30 / 30-60 / 60-99 at the same NME; 45 degrees fewer
// (bench/landmarks/turned_heads.txt, fourteenth round).
constexpr float kCnnRollRad = 0.5235988f;

// Refinement passes (BoxFitMode::cnn_refine_passes, TrackMode::refine_passes):
// the start a CNN box gives a turned head often ends near the face but not on
// it (bench/landmarks/turned_heads.txt, ninth to twelfth rounds). With the
// rolled starts, up to 3 tracking passes from that fit, each confirmed by one
// more at the keep share, find 0.4 / 3.1 / 10.0 points more of the held-out
// faces by |yaw| 0-30 / 30-60 / 60-99 than the rolled starts alone (sixteenth).
constexpr int kRefinePasses = 3;

// The confirming pass of BoxFitMode::cnn_refine_confirm: none; at
// kKeepConfidenceShare x min_confidence (what tracking mode needs on the next
// frame); at min_confidence (the detection test twice running).
enum class RefineConfirm { kNone, kAtKeepShare, kAtMinConfidence };

struct BoxFitMode {
  int lead_stages = kDetectionLeadStages;
  bool model_lead = true;
  int mirror_stages = 0;
  float cnn_side_margin = kCnnSideMargin;  // detect_cnn_and_fit's
  // detect_cnn_and_fit: a refused profile fit of a CNN box is fitted again by up
  // to this many tracking passes from its own shape (track_in_view), stopping at
  // the first accepted one; with cnn_refine_frontal the frontal fit too.
  int cnn_refine_passes = kRefinePasses;
  bool cnn_refine_frontal = false;
  // A fit only those passes brought to the confidence test counts only if one
  // more tracking pass keeps it (RefineConfirm): a false fit on a background
  // reaches the test at one pass and falls at the next.
  RefineConfirm cnn_refine_confirm = RefineConfirm::kAtKeepShare;
  // detect_cnn_and_fit: a CNN box none of whose upright fits is accepted is
  // fitted again from starts turned by +cnn_roll_rad, then -cnn_roll_rad; 0: not.
  float cnn_roll_rad = kCnnRollRad;
  // Both rolled starts are fitted and the more confident accepted fit wins
  // (instead of the first accepted one, +cnn_roll_rad first).
  bool cnn_roll_best = false;
  // detect_cnn_and_fit: the confidence a fit of a CNN box needs in the frontal
  // view and in the profile views (none: the search's min_confidence). A CNN box
  // is a face test of its own, so its fits may be held to a lower bar than the
  // cascade's (bench/landmarks/turned_heads.txt, twenty-second round).
  std::optional<float> cnn_frontal_confidence;
  std::optional<float> cnn_profile_confidence;
  // detect_cnn_and_fit: when no box gives an accepted fit, the largest box is
  // fitted again (upright, every view) with its start moved sideways by
  // +-cnn_shift_starts of its width, then (cnn_scale_starts) with the box scaled
  // by 1 -+ cnn_scale_starts about its centre; the first accepted fit wins; 0: not.
  // A turned face's CNN box sits off the face by a share of its width that the
  // box mapping cannot know (twenty-third round).
  float cnn_shift_starts = 0.0f;
  float cnn_scale_starts = 0.0f;
  // detect_cnn_turned_frame_and_fit: the turn of the frame the CNN also searches,
  // each way (0: not). The network gives a head on its side no box upright.
  // 60 degrees: on PAR's fold models it finds 3 more faces at 0-30 degrees of
  // yaw and 1 at 30-60, moves no other fit and accepts no more face-free crops
  // (bench/landmarks/turned_heads.txt, thirty-third round).
  float cnn_frame_roll_rad = 1.04719755f;  // 60 degrees
  // A CNN box's accepted fit counts only if the longer side of its points' box
  // is at least this share of the box's longer side (0: no check). The box is
  // calibrated to frame the 68 points, so a fit that has shrunk to a fraction
  // of it has left the face (e.g. a whole face fitted onto one eye:
  // turned_heads.txt, twenty-sixth and twenty-seventh rounds).
  float cnn_min_fit_share = 0.0f;
  // contest_frontal_fit's margin over the frontal fit's confidence; none: no contest.
  // 0: the more confident model wins (turned_heads.txt, seventh round: candidate Q0).
  std::optional<float> profile_contest_margin = 0.0f;
};

DetectionFit fit_first_accepted(SdmRegressor& regressor, const cv::Mat& gray, const std::vector<FaceBox>& boxes,
                                float min_confidence, int max_candidates = kMaxDetectionCandidates,
                                const BoxFitMode& mode = {});
// The same with each box fitted by the model of its view (ViewRegressors,
// view_fit.h); a box of a view without a model is skipped. The mirrored view
// (mode.mirror_stages) refines frontal fits only.
DetectionFit fit_first_accepted(const ViewRegressors& regressors, const cv::Mat& gray,
                                const std::vector<FaceBox>& boxes, float min_confidence,
                                int max_candidates = kMaxDetectionCandidates, const BoxFitMode& mode = {});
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

// The profile search (FaceDetector::detect_profile, around `hint` first) and
// the fit of its boxes by the profile model (nothing without one).
DetectionSearch detect_profile_and_fit(FaceDetector& detector, const ViewRegressors& regressors, const cv::Mat& gray,
                                       const cv::Rect* hint, float min_confidence, const BoxFitMode& mode);

// The CNN detector's boxes (CnnFaceDetector: at most kMaxDetectionCandidates,
// largest first as the cascades'), each fitted by the frontal model and, where that
// fit is refused, by the profile model in both views (start_for_points_box):
// the box says nothing about which way the head is turned. A profile fit
// counts only if it is clearly better than the other side's. The first box
// with an accepted fit is the face. With `colour` (the same frame in BGR, may be
// null) the CNN runs on it, the fits on `gray`: the network was trained on colour
// photos (bench/landmarks/turned_heads.txt, nineteenth round).
DetectionSearch detect_cnn_and_fit(CnnFaceDetector& detector, const ViewRegressors& regressors, const cv::Mat& gray,
                                   float min_confidence, const BoxFitMode& mode, const cv::Mat* colour = nullptr);

// The CNN search of the still commands (the tracker runs the two halves on
// different frames of its search cycle): detect_cnn_and_fit
// on gray, and when none of its boxes gives an accepted fit, again on the
// frame's colour, if `colour` (may be empty) gives a BGR image (an empty Mat:
// no colour). The network was trained on colour photos and finds more turned
// heads there, but its colour boxes alone move faces the gray ones fit well
// (bench/landmarks/turned_heads.txt, nineteenth and twentieth rounds).
// search_ms is both runs' detector time; boxes, tried and first count both runs
// (the gray run's first fit is `first`).
DetectionSearch detect_cnn_gray_then_colour(CnnFaceDetector& detector, const ViewRegressors& regressors,
                                            const cv::Mat& gray, const std::function<cv::Mat()>& colour,
                                            float min_confidence, const BoxFitMode& mode);

// The CNN on the gray frame turned by +mode.cnn_frame_roll_rad, then by -it,
// about its centre (nothing if that is 0): each box it gives there is the box
// turned back in this frame, fitted here from starts turned by the same angle
// (frontal, then the profile sides, as a rolled start of detect_cnn_and_fit).
// The accepted box carries that roll (FaceBox::roll_rad); search_ms is both runs'
// detector time (bench/landmarks/turned_heads.txt, twenty-sixth round).
DetectionSearch detect_cnn_turned_frame_and_fit(CnnFaceDetector& detector, const ViewRegressors& regressors,
                                                const cv::Mat& gray, float min_confidence, const BoxFitMode& mode);
// One side of it, the frame turned by roll_rad alone: the tracker's turned-frame
// entries of the search cycle, one side each, so that a frame runs one network.
DetectionSearch detect_cnn_frame_turned_by_and_fit(CnnFaceDetector& detector, const ViewRegressors& regressors,
                                                   const cv::Mat& gray, float min_confidence, const BoxFitMode& mode,
                                                   float roll_rad);

// Detection mode's fit from a fitted shape in a view: the start a detector box
// on that shape gives (box_start_for), the detection lead, then the cascade.
FitResult refit_from_shape(const ViewRegressors& regressors, FaceView view, const cv::Mat& gray, const Shape& shape);

ViewedFit switch_view_if_turned(const ViewRegressors& regressors, const cv::Mat& gray, const ViewedFit& current,
                                float min_confidence, const ViewSwitch& rule = {});

// A second opinion on a frontal fit detection mode accepted (with
// mode.profile_contest_margin and a profile model): the profile model fits the
// face in both views from it (refit_from_shape); the better side replaces the
// frontal fit if it is accepted and beats the other side by mode.cnn_side_margin
// and the frontal fit's confidence by the contest margin. The frontal model
// accepts bad fits of some turned faces whose estimated yaw stays below the
// hand-over's: with the contest at margin 0 the held-out turned faces' NME fell
// from 6.77 / 7.09% to 5.70 / 5.86% (30-60 / 60-99; frontal faces 3.27 -> 3.19%)
// (bench/landmarks/turned_heads.txt, seventh round).
ViewedFit contest_frontal_fit(const ViewRegressors& regressors, const cv::Mat& gray, const ViewedFit& current,
                              float min_confidence, const BoxFitMode& mode);

// Whether `candidate` is another face than `current` and the nearer one: its
// points' box at least kNearerFaceAreaRatio times the area of `current`'s, and
// neither box's centre inside the other box. At acquisition the face followed is
// the nearer one: the upright search runs first and can take a small frontal
// face in the background of the large turned face of the user, which only the
// CNN search finds (bench/landmarks/turned_heads.txt, sixty-first round).
constexpr float kNearerFaceAreaRatio = 2.0f;
bool is_nearer_other_face(const Shape& candidate, const Shape& current);

// What detection mode does with an accepted fit before it reports it, in the
// tracker and in the still commands alike: the profile contest
// (contest_frontal_fit), then the hand-over by `rule` (switch_view_if_turned).
ViewedFit settle_detected_view(const ViewRegressors& regressors, const cv::Mat& gray, const ViewedFit& found,
                               float min_confidence, const BoxFitMode& mode, const ViewSwitch& rule = {});

// Tracking mode on one frame: the previous frame's view's model from its shape
// (track_in_view); if the classifier refuses that fit and `refit` is set, the
// view's model fits again as detection mode does, from the start a detector box
// on the previous shape would give (box_start_for, fit_restarted): the cascade
// is trained mostly on such starts, and a tracked face the first fit loses is
// often kept by this one (bench/landmarks/turned_heads.txt, fifth round). The
// accepted fit is refined by the mirrored view if `mirror` and the view is
// frontal, then handed over (switch_view_if_turned). Nothing when every fit is
// refused: the face is lost.
struct TrackMode {
  bool mirror = false;
  bool refit = true;
  // A refused tracking fit is first fitted again by up to this many tracking
  // passes from its own shape, stopping at the first kept one (as
  // BoxFitMode::cnn_refine_passes does for a CNN box's fits).
  int refine_passes = kRefinePasses;
  // The frontal view's tracking start keeps the previous shape's deviation along
  // this many of the shape prior's largest modes (tracking_start; 0 = the aligned
  // mean shape, the default), while the previous fit's |estimated yaw| is below
  // start_modes_below_deg (0 = at any yaw).
  int start_modes = kTrackingStartModes;
  float start_modes_below_deg = kTrackingStartModesBelowDeg;
  int start_modes_for(const Shape& previous, FaceView view) const {
    if (view != FaceView::kFrontal || start_modes <= 0) return 0;
    if (start_modes_below_deg > 0.0f && std::abs(estimated_yaw_deg(previous)) >= start_modes_below_deg) return 0;
    return start_modes;
  }
};
// A tracked face is kept while its fit's confidence is at least this share of
// min_confidence (a new face needs min_confidence itself): with the refit, it
// keeps 95% of the held-out profile faces 10 frames on an unchanged photo
// against 88% without either (bench/landmarks/turned_heads.txt, fifth round).
constexpr float kKeepConfidenceShare = 0.6f;
std::optional<ViewedFit> track_and_hand_over(const ViewRegressors& regressors, const cv::Mat& gray,
                                             const ViewedFit& previous, float min_confidence, const TrackMode& mode,
                                             const ViewSwitch& rule = {});

// The profile cascade a profile model's box mapping was fitted to (its path in
// opencv-data's folders): empty when it is not installed, or when the model was
// fitted to the CNN detector's boxes (is_cnn_detector_name), which is no cascade.
std::string profile_cascade_path_for(const SdmModel& profile);

// The model's detector settings, with the cascade it was fitted with unless
// `override_path` names another one.
DetectorOptions detector_options_for(const SdmModel& model, const char* override_path, int min_face_px);

// What the landmark stage is built from (the tracker fills it from its
// configuration): null paths mean the bundled files.
struct LandmarkStageConfig {
  const char* landmark_model_path = nullptr;  // null = the bundled landmarks68.ftlm
  const char* detector_path = nullptr;        // null = the cascade the model was fitted with
  int min_face_px = 0;
  float min_confidence = 0.5f;
  int landmark_views = 1;  // LandmarkTracker's views_when_tracking
};

// The landmark stage as ft_create configures it: the model and detector of
// `config`, the bundled profile model with the search its box mapping was fitted
// to (the CNN detector or the profile cascade; none if that is not installed).
// Throws Status::kNotFound / Status::kBadModel with a message naming the file.
std::unique_ptr<LandmarkTracker> make_landmark_tracker(const LandmarkStageConfig& config);
// The same from loaded models: `profile` (may be null) gets the search its box
// mapping was fitted to, and is left out when that search is not installed.
std::unique_ptr<LandmarkTracker> make_landmark_tracker(std::shared_ptr<const SdmModel> model, DetectorOptions detector,
                                                       std::shared_ptr<const SdmModel> profile, float min_confidence,
                                                       int landmark_views);

}  // namespace ft
