// ft::FaceKernel - the 3D stage: 68 landmarks in, head pose, person shape,
// animation units and metric measures out (paper Sections 3-5).
//
// Represents: one tracked face. process() runs, per frame:
//   validate the points (NaN/Inf/outside the image = missing; too few or a
//   degenerate layout = tracking lost) -> initialise the pose with PnP on the
//   (registered or neutral) shape when not tracking, else predict (zero-order or
//   constant-velocity model, M = time since the previous frame, fading memory;
//   the pose fades further when a chi-square test finds more motion than the
//   model predicts, and the constant-velocity model's rates become uncertain
//   when it does so twice in a row) -> one EKF update of pose, shape (only
//   while the person is being registered) and animation together (or, with
//   alternating_updates, the paper's pose -> shape -> animation block
//   updates, each relinearised)
//   -> pose, AUs and measures with their standard deviations.
// Before the update the outer mouth corner on the side turning away slides
// outward along its blend line by config.mouth_corner_far_slide * |sin yaw|,
// yaw the head's turn away from the line of sight (turned_away_yaw())
// (FaceProjection::set_corner_shift): seen turned, that corner's annotation is
// where the lip outline ends. The metric measures use the unshifted corners.
// Registration: shape units and face proportions are updated while tracking
// until they have converged - over the last config.registration_window frames
// their uncertainty, projected into the image, stopped shrinking and their
// change moved the landmarks little against the landmark noise - or at most
// for config.registration_frames tracked frames; then they are frozen
// (shape_registered);
// reset_registration() starts it again; reset() forgets everything.
// Requires: a FaceBasis that outlives the kernel.
// Promises: results never carry NaN/Inf; while not tracking every output is
// zero. Throws ft::Error(Status::kInvalidArgument) for a timestamp that is not
// after the previous one (the state is then unchanged).
// Thread safety: none; one thread drives a kernel (ft::Tracker serialises it).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "face3d/face_basis.h"
#include "kernel/animation_units.h"
#include "kernel/ekf.h"
#include "kernel/eye_closure.h"
#include "kernel/projection.h"

namespace ft {

// One frame's landmarks: pixels, 0-based, iBUG order; NaN = missing.
struct KernelInput {
  std::array<std::array<float, 2>, kLandmarkCount> points{};
  // Points the landmark stage marks as hidden by the head itself (turned away):
  // left out of the update like missing ones (default: none hidden).
  std::array<bool, kLandmarkCount> hidden{};
  int image_width = 0, image_height = 0;
  int64_t timestamp_us = 0;  // must increase from frame to frame
  bool arrival_time = false; // the caller gave no timestamp: timestamp_us is the arrival time (steady clock)
};

// How the pose moves between frames (docs/kernel.md). The values are those of
// the public ft_motion_model (checked in src/capi/kernel_map.h).
enum class MotionModel : int32_t {
  kZeroOrder = 0,         // the paper's model (eq. 14-15): state constant between frames
  kConstantVelocity = 1,  // pose velocity in the state: less lag for the same jitter
};

// Where a landmark source puts the jaw (iBUG 0-16). The values are those of the
// public ft_jaw_convention (checked in src/capi/kernel_map.h).
enum class JawConvention : int32_t {
  // On the face's outline as seen: the silhouette, which slides over the cheek
  // as the head turns (300-W's hand annotation, dlib, our landmark stage).
  kOutline = 0,
  // Fixed points of the 3D face, drawn where they project even when the cheek
  // hides them (a fitted 3D face's: AFLW2000-3D, 300W-LP, 3DDFA).
  kSurface = 1,
};

struct KernelConfig {
  float focal_length_px = 0;            // 0 = image width
  float principal_x = 0, principal_y = 0;  // 0 = image centre
  double interpupillary_mm = 63.0;
  MotionModel motion_model = MotionModel::kZeroOrder;
  double fading_alpha = 1.01;
  bool robust_landmarks = false;
  int registration_frames = 60;          // upper bound: frozen after this many tracked frames anyway
  // Convergence test (docs/kernel.md, "Registration"), in the image and in
  // units of each landmark's noise (RMS over the landmarks): over the last
  // registration_window frames the displacement the shape's uncertainty
  // allows (given the pose) shrank by less than this fraction - the frames no
  // longer teach the filter about the shape - and the shape moved the
  // landmarks by less than this per frame on average.
  int registration_window = 10;
  double registration_shrink_tolerance = 0.01;
  double registration_change_tolerance = 0.02;
  // Views that teach the shape: while registering, a frame updates the shape
  // only when the camera sees the head from a new direction - its line of
  // sight in the head frame is more than this many degrees from that of every
  // frame that taught the shape before (the first tracked frame always does).
  // The same view again adds no evidence about the face's 3D shape: a real
  // landmark model's errors on one face repeat from frame to frame, and
  // counting them once per frame let a still face's shape units trade against
  // its pose (docs/kernel.md, "Registration"). Turns in the image plane do not
  // change the line of sight. The convergence test above counts these frames
  // only; registration_frames still counts every tracked frame.
  // 0 = every tracked frame teaches the shape. Default 2 with the first 10
  // frames teaching and the measured white share below (W10, pose_cv.txt,
  // twentieth and twenty-second rounds): a still face's pose settles within
  // a second instead of walking while the shape registers.
  double registration_view_change_deg = 2;
  // With registration_view_change_deg > 0, what a frame whose view repeats one
  // that taught the shape still teaches it. Its landmark error is taken as a
  // part that repeats with the view plus a white part, this fraction of the
  // variance: n frames of one view then hold the information of one frame of
  // variance (1 - w) + w / n, and the n-th frame gives the shape the increment
  // over n - 1 frames - in a joint update with the pose and AUs at that share
  // of the frame's information, the rest going to pose and AUs alone, so the
  // frame counts once for them. 0: repeated views teach nothing (only new
  // views do); 1: as much as a new view (every frame teaches fully, but the
  // convergence test still counts new views only);
  // < 0: measured while registering, from how the post-fit residuals of the
  // inner landmarks change from frame to frame (white errors change by their
  // full size, repeating ones not at all). The alternating filter learns from
  // new views only.
  double repeated_view_white_fraction = -1;
  // With registration_view_change_deg > 0: the first this many tracked frames
  // of a registration teach the shape whatever their view, as every frame does
  // without the view test (0 = the first frame only). A still face then
  // registers from a few frames rather than one, and stops there; a moving one
  // goes on learning from its new views (pose_cv.txt, nineteenth round).
  int registration_first_frames_teach = 10;
  // Measurement noise of each landmark, one standard deviation in units of the
  // inter-ocular distance (outer eye corners). The tracker sets it from the
  // landmark model's measured residuals; the default is a uniform placeholder
  // for landmarks of unknown origin (pushed by the caller).
  std::array<double, kLandmarkCount> landmark_sigma_iod = uniform_sigma(kUnknownOriginSigmaIod);
  // The noise assumed for landmarks of unknown origin (unknown_origin_sigma_iod(),
  // what ft_push_landmarks' points get): the uniform 0.02 IOD times these on the
  // jaw's sides (iBUG 0-5, 11-16), the chin (6-10) and the brows (17-26), where
  // 68-point conventions and annotators differ most (bench/kernel/pose_cv.txt,
  // eleventh to thirteenth rounds: the brows at 2, chosen on held-out folds of
  // labelled real faces; a looser jaw helps those too but costs the metric
  // mouth height on 300-W's annotations, whose jaw is a silhouette).
  double unknown_origin_jaw_scale = 1.0;
  double unknown_origin_chin_scale = 1.0;
  double unknown_origin_brow_scale = 2.0;
  // The same for pushed landmarks whose jaw is JawConvention::kSurface (the
  // brows as above), and whether their jaw still gets the contour treatment
  // below (its noise along the jaw line and growing on the side turning away),
  // which a jaw that does not slide does not need. Chosen by nested CV on the
  // labelled AFLW2000 dev faces (bench/kernel/pose_cv.txt, fourteenth round):
  // the jaw's sides at 16x (all but off: a fitted 3D face's jaw, seen through
  // the cheek, tells the pose little), the chin at 2x, no contour treatment.
  double surface_jaw_scale = 16.0;
  double surface_chin_scale = 2.0;
  bool surface_jaw_as_contour = false;
  double fixed_sigma_px = 0;     // > 0: use this noise (pixels) for every landmark instead
  double min_sigma_px = 0.3;     // floor, so sub-pixel claims never make the filter rigid
  // Jaw contour points (iBUG 0-16) slide along the jaw line as the head turns,
  // so their error lies mostly along the contour: each one's noise is split
  // into the direction along the jaw line (x contour_noise_factor) and across
  // it (x contour_normal_noise_factor), both grown on the side turning away.
  double contour_noise_factor = 3.0;
  double contour_normal_noise_factor = 1.5;
  // Which turn decides the jaw side that shows its silhouette and the far mouth
  // corner: false, the reported yaw; true, the head's turn away from the line
  // of sight (turned_away_yaw()), which a turn in the image plane or a head off
  // the image centre leaves as it is (docs/kernel.md, "Real faces").
  bool turn_from_line_of_sight = true;
  // The eyebrow landmarks' (iBUG 17-26) noise times this (1 = as given).
  double brow_noise_factor = 1.0;
  // The outer mouth corner on the side turning away is seen where the lip
  // outline ends, outward of Candide's corner (measured on the 300-W training
  // faces, docs/kernel.md "Table 3"): its blend weight (37.5 % towards the
  // inner corner, correspondence.cpp) is lowered by this times |sin yaw| each
  // frame, from the pose before the update (0.9 picked with that weight on
  // the even half of the 2012 training faces, checked on the odd half).
  // 0 = the fixed blends.
  double mouth_corner_far_slide = 0.9;
  // Experiments only: both outer mouth corners' base blend weight (Candide's
  // lip corner towards its inner corner) instead of the table's
  // (correspondence.cpp), applied as a shift of the table's weight, so the
  // far corner's slide starts from it. < 0 = the table's weight.
  double mouth_corner_blend = -1;
  // How each frame's landmarks update the state (docs/kernel.md, "Filter"):
  // false (default): one EKF update of pose, shape (while registering) and
  //   animation together, so the frame's evidence is counted once;
  // true: the paper's alternating strategy (Section 4), one EKF update per
  //   block in the order pose -> shape -> animation, each relinearised and
  //   each using the whole frame again.
  bool alternating_updates = false;
  // Adaptive fading memory (beyond the paper; 0 = off): before the update, the
  // pose correction the frame asks for is tested against the predicted pose
  // covariance; when its chi-square (6 dof) exceeds this gate (16.8 = 1 % false
  // alarms) the head moved more than the motion model expects, and the pose
  // rows of P fade by that chi-square for this frame (alpha_k = d^2 instead of
  // alpha). This lets the process noise below be small (little jitter) without
  // lag on real motion.
  double maneuver_gate_chi2 = 16.8;
  // How much a manoeuvre fades the pose: kConsistent (default) by the factor
  // that brings the test statistic down to its mean (6), so a false alarm just
  // over the gate costs little memory, but never more than d^2; kChi2 by the
  // statistic d^2 itself.
  enum class ManeuverFading { kConsistent, kChi2 };
  ManeuverFading maneuver_fading = ManeuverFading::kConsistent;
  // Process noise, one standard deviation per sqrt(second) (zero-order model),
  // or of the pose velocity per sqrt(second) (constant-velocity model).
  double rotation_rate_deg = 0.03;
  double translation_rate_mm = 1.0;
  double animation_rate = 0.5;
  double shape_rate = 0.02;              // while registering
  // Prior standard deviations of the person's shape before registration: the
  // 14 shape units and the face's height and depth relative to its width.
  double shape_prior_std = 0.5;
  double aspect_prior_std = 0.08;
  // Prior standard deviation of the animation units at a cold start.
  double animation_prior_std = 0.5;
  // Constant-velocity model (docs/kernel.md, "Constant velocity"): each pose
  // coordinate keeps the zero-order random walk above (times
  // cv_pose_noise_fraction) and gains a rate driven by white acceleration
  // noise of these densities (per second per sqrt(second)), discretised
  // exactly; the rates persist (velocity_damping_s = 0) unless given a decay
  // time constant, and the fading memory alpha leaves them alone unless
  // fade_rates. Their uncertainty grows on manoeuvres: when the manoeuvre test
  // fires (on two frames in a row, unless !rate_boost_needs_repeat) the rates
  // get maneuver_rate_boost x the pose variance the fading added, over dt^2
  // (a change of pose that unexpected, made by a change of rate within the
  // frame).
  double rotation_accel_deg = 0.002;
  double translation_accel_mm = 3.0;
  double velocity_damping_s = 0;
  double cv_pose_noise_fraction = 1.0;
  bool fade_rates = false;
  double maneuver_rate_boost = 1.0;
  bool rate_boost_needs_repeat = true;

  // The paper's filter as the previous kernel version ran it: alternating
  // block updates, fixed fading memory, the process noise tuned for it.
  static KernelConfig paper_filter() {
    KernelConfig k;
    k.alternating_updates = true;
    k.registration_view_change_deg = 0;  // the paper registers from every frame
    k.maneuver_gate_chi2 = 0;
    k.rotation_rate_deg = 6.0;
    k.translation_rate_mm = 30.0;
    k.animation_rate = 3.0;
    k.rotation_accel_deg = 60.0;
    k.translation_accel_mm = 300.0;
    return k;
  }

  static std::array<double, kLandmarkCount> uniform_sigma(double v) {
    std::array<double, kLandmarkCount> a{};
    a.fill(v);
    return a;
  }

  std::array<double, kLandmarkCount> unknown_origin_sigma_iod(JawConvention jaw = JawConvention::kOutline) const {
    const bool surface = jaw == JawConvention::kSurface;
    const double jaw_scale = surface ? surface_jaw_scale : unknown_origin_jaw_scale;
    const double chin_scale = surface ? surface_chin_scale : unknown_origin_chin_scale;
    std::array<double, kLandmarkCount> a = uniform_sigma(kUnknownOriginSigmaIod);
    for (int i = 0; i <= kLastJawPoint; ++i)
      a[static_cast<size_t>(i)] *= i >= kFirstChinPoint && i <= kLastChinPoint ? chin_scale : jaw_scale;
    for (int i = kFirstBrowPoint; i <= kLastBrowPoint; ++i) a[static_cast<size_t>(i)] *= unknown_origin_brow_scale;
    return a;
  }
  static constexpr double kUnknownOriginSigmaIod = 0.02;
};

struct KernelResult {
  bool tracking = false;
  std::string lost_reason;  // why tracking is off, "" while tracking
  Eigen::Vector3d rotation_deg = Eigen::Vector3d::Zero(), rotation_std_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d translation_mm = Eigen::Vector3d::Zero(), translation_std_mm = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion = Eigen::Vector4d::Zero();  // w, x, y, z
  std::array<double, kAuCount> au{}, au_std{};
  double eyelid_mm[2] = {0, 0};  // subject's left, right
  double neutral_eyelid_mm[2] = {0, 0};  // the fitted face's lid opening at neutral animation
  double mouth_width_mm = 0, mouth_height_mm = 0;
  bool shape_registered = false;
  Eigen::Matrix2Xd projected_landmarks;  // model landmarks in the image (2 x 68), empty when lost
  double rms_residual_px = 0;            // over the valid landmarks
};

// (D + H P H^T)^-1 X for a positive diagonal D (given as its diagonal), an m x k H,
// a k x k covariance P (positive semi-definite) and X with m rows, by
// Woodbury's identity (no m x m factorisation). Exposed for its test.
Eigen::MatrixXd solve_landmark_noise(const Eigen::VectorXd& diagonal, const Eigen::MatrixXd& H, const Eigen::MatrixXd& P,
                                     const Eigen::MatrixXd& X);

class FaceKernel {
 public:
  FaceKernel(const FaceBasis& basis, const KernelConfig& config);

  KernelResult process(const KernelInput& input);
  void reset();
  void reset_registration();
  // The landmark stage lost the face: the next frame starts cold (PnP); the
  // person's registered shape is kept.
  void landmarks_lost() {
    tracking_ = false;
    blinks_.lost();
  }
  void set_landmark_sigma_iod(const std::array<double, kLandmarkCount>& sigma) { config_.landmark_sigma_iod = sigma; }
  // The landmark source's jaw convention: with kSurface (and not
  // config.surface_jaw_as_contour) the jaw points are measured like the inner ones.
  void set_jaw_convention(JawConvention jaw) { jaw_convention_ = jaw; }
  // The landmark source's level reference (degrees): the reported rotation is
  // the fitted one turned by Rx(level_pitch_deg) in the head frame, so > 0
  // lowers the reported pitch of a level head. It calibrates where a landmark
  // source's convention puts the model face's level (docs/kernel.md, "Real
  // faces"); the fit, the mesh and the projected landmarks are not moved.
  // fades_with_yaw: the offset is level_pitch_deg cos^2(yaw) of the fitted yaw (a source
  // whose convention shows most on a frontal face).
  // gain: the offset grows by gain x the fitted head's pitch away from the line of
  // sight (degrees, faded alike), so a near-frontal head's reported pitch is about
  // (1 - gain) x its fitted one - level_pitch_deg: a source whose points follow a
  // nod at only part of its swing (gain < 0 widens it back). The reported pitch
  // std is scaled by the same factor, |1 - gain x fade|.
  void set_level_pitch_deg(double deg, bool fades_with_yaw = false, double gain = 0.0) {
    level_pitch_deg_ = deg;
    level_fades_with_yaw_ = fades_with_yaw;
    level_gain_ = gain;
  }
  // The landmark source's own neutral geometry near frontal: the model's 68
  // landmarks move by w x offset (3 x 68, model units), w = 1 while the fitted
  // turn from the line of sight is below full_below_deg, falling linearly to 0
  // at zero_from_deg (set per frame from the state before its update). For a
  // source whose points follow a convention of their own on near-frontal faces
  // (the landmark model's points swing less with a nod than the annotation's:
  // docs/kernel.md, "Real faces"), fitted there with a table learned on its own
  // points, while turned heads keep the shared table. Empty offset = none.
  void set_source_geometry(const Eigen::Matrix3Xd& offset, double full_below_deg, double zero_from_deg) {
    source_offset_ = offset;
    source_full_below_deg_ = full_below_deg;
    source_zero_from_deg_ = zero_from_deg;
  }
  // The landmark source's eye closure gain and std scale (EyeClosureConfig): 1, 1 for lids that
  // meet when shut and independent landmark errors.
  void set_eye_closure_source(double gain, double std_scale) { eyes_.set_source(gain, std_scale); }

  bool tracking() const { return tracking_; }
  double last_pose_fading() const { return last_pose_fading_; }  // 1 = no manoeuvre on the last frame
  bool shape_registered() const { return registered_; }
  // The tracked frame (1-based, counted from the start of registration) on
  // which the shape froze; 0 while registering.
  int registered_at_frame() const { return registered_at_frame_; }
  // The tracked frames that taught the shape so far (registration_view_change_deg).
  int shape_teaching_frames() const { return static_cast<int>(registration_views_.size()); }
  const KernelConfig& config() const { return config_; }
  const FaceProjection& projection() const { return projection_; }
  // Per eye (subject's left, right): closed now, closures counted, the last one's start and length.
  const std::array<EyeEvents, 2>& eye_events() const { return blinks_.eyes(); }
  const BlockKalmanFilter& filter() const { return filter_; }
  CameraIntrinsics camera() const { return camera_; }

  // The fitted Candide-3 mesh projected into the last frame; false when not tracking.
  bool projected_mesh(std::vector<cv::Point2f>& vertices, std::vector<cv::Vec3i>& triangles) const;

 private:
  struct Measurements {
    Eigen::VectorXi rows;          // indices into the 136 stacked (u, v) rows
    Eigen::VectorXd z;             // measured values of those rows
    Eigen::VectorXd base_variance; // pixels^2, before robust re-weighting, in the noise frame below
    // Per landmark (pairs of rows): the unit direction along the jaw line of a
    // contour point, whose two rows then mean (across, along) the contour
    // instead of (u, v); zero for the other landmarks.
    Eigen::Matrix2Xd along;
    // Residuals or Jacobian rows (one row per entry of `rows`), in place, from
    // image (u, v) into that noise frame.
    void to_noise_frame(Eigen::Ref<Eigen::MatrixXd> rows_uv) const;
  };

  bool collect(const KernelInput& in, Measurements& m, std::string& reason) const;
  bool initialise(const Measurements& m);
  void predict(double dt);
  // Sets the far mouth corner's blend shift from the current pose estimate.
  void slide_far_mouth_corner();
  // Sets the projection's neutral offset for the current pose (set_source_geometry).
  void place_source_geometry();
  // The landmarks' projection of the current state and its Jacobian (2 rows per landmark).
  struct Linearisation {
    Eigen::Matrix2Xd uv;
    Eigen::MatrixXd J;
  };
  Linearisation linearise() const;
  // One EKF update of `block`, linearised at `at` (the current state's linearisation).
  // variance_scale multiplies the landmark noise variance (a share 1 / scale of the frame's information).
  bool update_block(const std::vector<int>& block, const Measurements& m, const Linearisation& at, double& rms_px,
                    double variance_scale = 1.0);
  // Adaptive fading: widens the pose covariance when the frame's landmarks show
  // more motion than predicted (at the predicted state, linearised by `at`);
  // returns the fading factor used (1 = none). Moves P only, never x.
  double fade_pose_on_maneuver(const Measurements& m, const Linearisation& at, double dt);
  // The fading that makes chi2(fading) equal to the pose's 6 degrees of freedom.
  static double consistent_fading(const std::function<double(double)>& chi2);
  // Tracks the ratio of the seen to the assumed landmark noise (variance) for the manoeuvre test.
  // updated_states: how many states this frame's update fitted (its degrees of freedom used).
  void learn_noise_scale(const Measurements& m, const Eigen::VectorXd& residual_after, int updated_states);
  std::vector<int> pose_block() const;
  std::vector<int> shape_block() const;
  std::vector<int> animation_block() const;
  // pose, the shape (with_shape), animation
  std::vector<int> joint_block(bool with_shape) const;
  // The camera's direction seen from the head (unit vector in the head frame)
  // for the current state.
  Eigen::Vector3d line_of_sight_in_head() const;
  // How far the head is turned away from the camera about its vertical axis
  // (radians, > 0 as yaw: +X, the subject's left, turns away): the reported
  // yaw, or with turn_from_line_of_sight the angle of the line of sight.
  double turned_away_yaw() const;
  // How far the head is pitched away from the line of sight (radians, > 0 as the
  // reported pitch; equal to it for a head at the image centre).
  double pitch_from_line_of_sight() const;
  // True when the line of sight `now` is new (registration_view_change_deg).
  bool view_teaches_shape(const Eigen::Vector3d& now) const;
  // The share of a frame's information the shape gets on the view_repeats_-th
  // frame of one view (repeated_view_white_fraction); 1 on a new view.
  double repeated_view_share() const;
  // Adds this frame's post-fit residuals (`after`, rows of m) to the white share's sums.
  void measure_white_fraction(const Measurements& m, const Eigen::VectorXd& after);
  KernelResult lose(const std::string& reason);
  // The eye closures measured on this frame's lid landmarks (EyeClosureMeter)
  // replace the fitted model's in r (au, au_std, eyelid_mm); the events follow them.
  void measure_eyes(const KernelInput& in, KernelResult& r);
  // The published result; `projected` is the current state's landmark projection.
  KernelResult result(double rms_px, const Eigen::Matrix2Xd& projected) const;
  Eigen::MatrixXd initial_covariance() const;
  // The registration convergence test after this frame's update; true when
  // the shape may freeze now.
  bool registration_converged(const Measurements& m);
  void freeze_shape();
  void set_camera(int width, int height);

  const FaceBasis& basis_;
  KernelConfig config_;
  FaceProjection projection_;
  std::vector<int> pose_index_, shape_index_, animation_index_;  // state indices of each block
  BlockKalmanFilter filter_;
  CameraIntrinsics camera_;
  bool tracking_ = false;
  bool registered_ = false;
  int registration_count_ = 0;   // tracked frames since registration started
  struct RegistrationSample {
    double uncertainty;     // the shape's image uncertainty (noise units) on that frame
    Eigen::VectorXd shape;  // s and c after that frame's update
  };
  std::deque<RegistrationSample> registration_history_;  // the last registration_window + 1 teaching frames
  std::vector<Eigen::Vector3d> registration_views_;  // lines of sight of the frames that taught the shape
  int view_repeats_ = 0;  // frames since (and with) the last new view, while registering
  // The measured white share of the landmark error (repeated_view_white_fraction < 0)
  // is the ratio of these sums over the registration: the squared change of the
  // unexplained residuals from frame to frame, and their squared size (both frames).
  double residual_change_sum_ = 0, residual_size_sum_ = 0;
  Eigen::VectorXd last_residual_;  // the previous frame's post-fit residuals in noise units, per row (NaN = none)
  int registered_at_frame_ = 0;   // registration_count_ when the shape froze (0 = not yet)
  double last_pose_fading_ = 1.0;
  bool maneuver_before_ = false;  // the manoeuvre test fired on the previous frame
  double noise_scale_ = 1.0;  // seen / assumed landmark noise variance (manoeuvre test only)
  double level_pitch_deg_ = 0;  // the landmark source's level reference (set_level_pitch_deg)
  Eigen::Matrix3Xd source_offset_;       // set_source_geometry (3 x 68 or empty)
  double source_full_below_deg_ = 0, source_zero_from_deg_ = 0;
  JawConvention jaw_convention_ = JawConvention::kOutline;  // set_jaw_convention
  bool level_fades_with_yaw_ = false;
  double level_gain_ = 0;  // the level reference's gain on the line-of-sight pitch
  bool have_timestamp_ = false;
  int64_t last_timestamp_us_ = 0;
  bool last_arrival_time_ = false;  // the previous frame's timestamp was its arrival time
  // The person's shape survives a tracking loss (same person) until reset().
  Eigen::VectorXd kept_shape_;   // s and c
  Eigen::MatrixXd kept_shape_cov_;
  EyeClosureMeter eyes_;
  BlinkEvents blinks_;
};

}  // namespace ft
