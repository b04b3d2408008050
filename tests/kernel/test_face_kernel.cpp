// The kernel end to end on synthetic sequences with known truth, its bad-input
// behaviour, registration, and the C ABI entry ft_push_landmarks.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "face3d/correspondence.h"
#include "facetrack.h"
#include "kernel/kernel_evaluation.h"
#include "kernel/rotation.h"
#include "landmarks/pts_io.h"

namespace {

const std::string kModelPath = std::string(FT_SOURCE_DIR) + "/models/candide3.wfm";

const ft::FaceBasis& basis() {
  static const ft::FaceBasis b(ft::load_candide3(kModelPath));
  return b;
}

std::vector<ft::SyntheticFrame> sequence(const std::string& scenario, double noise, uint32_t seed = 5) {
  ft::SyntheticSpec spec;
  spec.scenario = scenario;
  spec.noise_px = noise;
  spec.seed = seed;
  return ft::make_synthetic_sequence(basis(), spec);
}

ft::KernelFigures figures(const std::vector<ft::SyntheticFrame>& frames, ft::MotionModel motion, double noise,
                          ft::KernelConfig config = ft::KernelConfig{}) {
  config.motion_model = motion;
  config.fixed_sigma_px = noise;
  ft::FaceKernel kernel(basis(), config);
  ft::KernelRun run = ft::run_kernel(kernel, frames);
  return ft::evaluate_run(run, frames, 10, 30.0);
}

// Ungated settings of about the same still-head jitter (docs/kernel.md).
constexpr double kUngatedZeroRotationDeg = 0.96, kUngatedCvAccelDeg = 2.048;

void expect_all_finite_or_zero(const ft::KernelResult& r) {
  EXPECT_TRUE(r.rotation_deg.allFinite() && r.translation_mm.allFinite() && r.rotation_std_deg.allFinite());
  for (double v : r.au) EXPECT_TRUE(std::isfinite(v));
  if (!r.tracking) {
    EXPECT_EQ(r.rotation_deg.norm(), 0.0);
    EXPECT_EQ(r.translation_mm.norm(), 0.0);
    EXPECT_FALSE(r.lost_reason.empty());
  }
}

// Issue 4 targets at 1.5 px (seed 5; docs/kernel.md reports seeds 1-8).
TEST(FaceKernel, TracksAPoseSweepWithinOneDegreePerAxis) {
  for (ft::MotionModel motion : {ft::MotionModel::kZeroOrder, ft::MotionModel::kConstantVelocity}) {
    ft::KernelFigures f = figures(sequence("sweep", 1.5), motion, 1.5);
    EXPECT_EQ(f.lost_frames, 0);
    for (int k = 0; k < 3; ++k) EXPECT_LE(f.pose_mae_deg[k], 1.0) << "motion " << static_cast<int>(motion) << " axis " << k;
    EXPECT_LT(f.au_mae, 0.2);
  }
}

TEST(FaceKernel, HoldsAStillHeadWithinATenthOfADegree) {
  for (ft::MotionModel motion : {ft::MotionModel::kZeroOrder, ft::MotionModel::kConstantVelocity}) {
    ft::KernelFigures f = figures(sequence("static", 1.5), motion, 1.5);
    for (int k = 0; k < 3; ++k) EXPECT_LE(f.static_std_deg[k], 0.1) << "motion " << static_cast<int>(motion) << " axis " << k;
    for (int k = 0; k < 3; ++k) EXPECT_LT(f.pose_mae_deg[k], 0.5) << "motion " << static_cast<int>(motion) << " axis " << k;
  }
}

// The closures report the lids, not the closure units: shut eyes read shut,
// half-lowered lids half, and closure units that the upper lid raiser cancels
// (the fit's own ambiguity) read open. Since 0.2.0 they are measured on each
// frame's lid landmarks (EyeClosureMeter), unfiltered: with 1.5 px noise on
// these eyes a frame's closure scatters by 0.1-0.2, which its std says (and an
// open eye reads a little shut on average: its neutral is the 75th percentile
// of its noisy ratios). So: each hold's median near the truth, every frame
// within 4 of its std. Frames
// from 0.2 s into each hold of the "lids" scenario (synthetic_sequence.h) to its end.
TEST(FaceKernel, EyeClosuresFollowTheLidsNotTheClosureUnits) {
  const std::vector<ft::SyntheticFrame> frames = sequence("lids", 1.5, 1);
  ft::KernelConfig config;
  config.fixed_sigma_px = 1.5;
  ft::FaceKernel kernel(basis(), config);
  ft::KernelRun run = ft::run_kernel(kernel, frames);
  ASSERT_EQ(run.lost_frames, 0);
  struct Hold {
    double start_s, end_s, left, right;
  };
  const Hold holds[] = {{2.3, 3.1, 1.0, 1.0}, {4.3, 4.7, 1.0, 0.0}, {5.9, 6.3, 0.0, 1.0},
                        {7.5, 8.6, 0.55, 0.55}, {9.8, 10.8, 0.0, 0.0}};
  double raiser_max = 0;
  for (const Hold& h : holds) {
    std::vector<double> left, right;
    for (int k = static_cast<int>(h.start_s * 30); k <= static_cast<int>(h.end_s * 30); ++k) {
      const ft::KernelResult& r = run.results[static_cast<size_t>(k)];
      const auto& truth = frames[static_cast<size_t>(k)].au;
      ASSERT_NEAR(truth[ft::kAuLeftEyeClosed], h.left, 1e-9) << "frame " << k;
      ASSERT_NEAR(truth[ft::kAuRightEyeClosed], h.right, 1e-9) << "frame " << k;
      EXPECT_GT(r.au_std[ft::kAuLeftEyeClosed], 0.0);
      EXPECT_LT(r.au_std[ft::kAuLeftEyeClosed], 0.35);
      EXPECT_NEAR(r.au[ft::kAuLeftEyeClosed], h.left, 4 * r.au_std[ft::kAuLeftEyeClosed]) << "frame " << k;
      EXPECT_NEAR(r.au[ft::kAuRightEyeClosed], h.right, 4 * r.au_std[ft::kAuRightEyeClosed]) << "frame " << k;
      EXPECT_NEAR(r.au[ft::kAuEyesClosed], 0.5 * (r.au[ft::kAuLeftEyeClosed] + r.au[ft::kAuRightEyeClosed]), 1e-9);
      left.push_back(r.au[ft::kAuLeftEyeClosed]);
      right.push_back(r.au[ft::kAuRightEyeClosed]);
      if (h.start_s > 9) raiser_max = std::max(raiser_max, r.au[ft::kAuUpperLidRaiser]);
    }
    std::nth_element(left.begin(), left.begin() + static_cast<long>(left.size() / 2), left.end());
    std::nth_element(right.begin(), right.begin() + static_cast<long>(right.size() / 2), right.end());
    EXPECT_NEAR(left[left.size() / 2], h.left, 0.15) << "hold from " << h.start_s << " s";
    EXPECT_NEAR(right[right.size() / 2], h.right, 0.15) << "hold from " << h.start_s << " s";
  }
  // The last hold is the ambiguous case for the fit: it does raise the raiser,
  // and the lids (measured directly) still read open.
  EXPECT_GT(raiser_max, 1.0);
}

TEST(FaceKernel, NoiselessLandmarksGiveAnAccuratePose) {
  ft::KernelFigures f = figures(sequence("static", 0.05), ft::MotionModel::kZeroOrder, 0.3);
  for (int k = 0; k < 3; ++k) EXPECT_LT(f.pose_mae_deg[k], 0.3) << k;
  EXPECT_LT(f.static_std_deg.maxCoeff(), 0.05);
}

// Table 3 (docs/kernel.md): the mouth corners' base blend and the far
// corner's slide were chosen together on the even half of the 300-W training
// faces (kernel-eval --faces --every 2 --offset 0) and beat the previous
// (0.3, 0.6) on the odd half; a change of either must be re-chosen that way.
TEST(FaceKernel, MouthCornerSettingsAreTheOnesChosenOnTrain) {
  const ft::KernelConfig defaults;
  EXPECT_EQ(defaults.mouth_corner_far_slide, 0.9);
  EXPECT_LT(defaults.mouth_corner_blend, 0.0);  // the table's weight
  for (int corner : ft::FaceBasis::kMouthCorners)
    EXPECT_EQ(ft::ibug68_to_candide3()[static_cast<size_t>(corner)].w, 0.375) << corner;
  // The experiment key moves both corners' base weight from the table's.
  std::vector<ft::SyntheticFrame> frames = sequence("static", 0.05);
  frames.resize(5);
  ft::KernelConfig config;
  config.fixed_sigma_px = 0.3;
  config.mouth_corner_blend = 0.3;
  ft::FaceKernel kernel(basis(), config);
  ft::run_kernel(kernel, frames);
  EXPECT_NEAR(kernel.projection().corner_shift()[0], 0.3 - 0.375, 1e-12);  // the near corner (yaw > 0)
}

// Table 3 (docs/kernel.md): on the side turning away the annotated mouth
// corner lies outward of Candide's, so that corner's blend slides outward by
// mouth_corner_far_slide * |sin yaw| and the one on the near side stays.
TEST(FaceKernel, TheFarMouthCornerSlidesOutwardWithYaw) {
  const ft::KernelConfig defaults;
  ASSERT_GT(defaults.mouth_corner_far_slide, 0.0);
  std::vector<ft::SyntheticFrame> frames = sequence("static", 0.05);  // yaw 10 degrees
  frames.resize(20);
  ft::KernelConfig config;
  config.fixed_sigma_px = 0.3;
  ft::FaceKernel kernel(basis(), config);
  ft::run_kernel(kernel, frames);
  const ft::StateLayout& L = kernel.projection().layout();
  const Eigen::VectorXd& x = kernel.filter().x();
  ASSERT_GT(x[L.rotation()], 5 * M_PI / 180);
  // The slide follows the head's turn away from the line of sight (its direction
  // to the camera in the head frame; turn_from_line_of_sight).
  ASSERT_TRUE(defaults.turn_from_line_of_sight);
  const Eigen::Vector3d sight =
      ft::head_rotation(x.segment<3>(L.rotation())).transpose() * (-x.segment<3>(L.translation())).normalized();
  const double yaw = std::atan2(-sight.x(), sight.z());
  ASSERT_GT(yaw, 5 * M_PI / 180);
  // iBUG 54 (index 1) is on the subject's left, which turns away for yaw > 0;
  // the shift comes from the pose before the last update, hence the tolerance.
  const Eigen::Vector2d shift = kernel.projection().corner_shift();
  EXPECT_NEAR(shift[1], -defaults.mouth_corner_far_slide * std::abs(std::sin(yaw)), 1e-3);
  EXPECT_EQ(shift[0], 0.0);
  // The shifted corner is further from the mouth's middle in the image than the table's blend.
  ft::FaceProjection fixed = kernel.projection();
  fixed.set_corner_shift(Eigen::Vector2d::Zero());
  Eigen::Matrix2Xd uv_fixed, uv_slid;
  fixed.project(kernel.filter().x(), kernel.camera(), uv_fixed, nullptr);
  kernel.projection().project(kernel.filter().x(), kernel.camera(), uv_slid, nullptr);
  EXPECT_GT((uv_slid.col(54) - uv_slid.col(51)).norm(), (uv_fixed.col(54) - uv_fixed.col(51)).norm() + 0.5);
}

TEST(FaceKernel, ConvergesFromAColdStartWithinTenFrames) {
  ft::KernelFigures f = figures(sequence("static", 1.5), ft::MotionModel::kZeroOrder, 1.5);
  EXPECT_GE(f.frames_to_pose_2deg, 1);
  EXPECT_LE(f.frames_to_pose_2deg, 10);
}

// Seed 6 at 3 px draws a noise false alarm of the manoeuvre test on frame 75;
// fading the pose by more than d^2 there jumped the pitch 2.5 deg out of the
// band (settled only at frame 77). The fading is capped at d^2.
TEST(FaceKernel, ANoiseFalseAlarmDoesNotThrowAStillHeadOutOfTheTwoDegreeBand) {
  ft::KernelFigures f = figures(sequence("static", 3.0, 6), ft::MotionModel::kZeroOrder, 3.0);
  EXPECT_GE(f.frames_to_pose_2deg, 1);
  EXPECT_LE(f.frames_to_pose_2deg, 10);
}

TEST(FaceKernel, FollowsAStepWithinAFewFramesWithEitherMotionModel) {
  auto frames = sequence("step", 1.5);
  for (ft::MotionModel motion : {ft::MotionModel::kZeroOrder, ft::MotionModel::kConstantVelocity}) {
    ft::KernelFigures f = figures(frames, motion, 1.5);
    ASSERT_GT(f.step_delay_ms, 0) << static_cast<int>(motion);
    EXPECT_LE(f.step_delay_ms, 100) << static_cast<int>(motion);
  }
}

// The ramp figures on a made-up estimate: two frames behind the truth is
// 66.7 ms at 30 fps; running 1 deg past the end of the turn is the overshoot.
TEST(KernelEvaluation, MeasuresTheDelayOnASteadyTurnAndTheOvershoot) {
  const auto ramp = sequence("ramp", 0.0);
  ft::KernelRun run;
  for (size_t k = 0; k < ramp.size(); ++k) {
    ft::KernelResult r;
    r.tracking = true;
    r.rotation_deg = ramp[k < 2 ? 0 : k - 2].rotation_deg;
    run.results.push_back(r);
  }
  ft::KernelFigures f = ft::evaluate_run(run, ramp, 10, 30.0);
  EXPECT_NEAR(f.ramp_lag_ms, 2000.0 / 30.0, 1e-6);
  EXPECT_NEAR(f.ramp_overshoot_deg, 0.0, 1e-9);
  run.results[run.results.size() - 20].rotation_deg[0] += 1.0;
  EXPECT_NEAR(ft::evaluate_run(run, ramp, 10, 30.0).ramp_overshoot_deg, 1.0, 1e-9);
  // Not a turn: no ramp figures.
  const auto step = sequence("step", 0.0);
  EXPECT_LT(ft::evaluate_run(ft::KernelRun{std::vector<ft::KernelResult>(step.size()), 0, 0}, step, 10, 30.0).ramp_lag_ms, 0);
}

// The constant-velocity model's point (issue 4): less lag for the same
// jitter. On a steady 60 deg/s turn (the "ramp") a zero-order filter trails
// the head by rate x its time constant; a constant-velocity filter learns the
// rate and does not. Means over seeds 1-4: one seed's delay carries its
// pose bias at large yaw too (a few ms either way).
struct LagAndJitter {
  double ramp_lag_ms = 0, still_std_deg = 0;
  int lost_frames = 0;
};

LagAndJitter mean_lag_and_jitter(ft::MotionModel motion, const ft::KernelConfig& config) {
  LagAndJitter m;
  constexpr int kSeeds = 4;
  for (uint32_t seed = 1; seed <= kSeeds; ++seed) {
    const ft::KernelFigures ramp = figures(sequence("ramp", 1.5, seed), motion, 1.5, config);
    m.ramp_lag_ms += ramp.ramp_lag_ms / kSeeds;
    m.lost_frames += ramp.lost_frames;
    m.still_std_deg += figures(sequence("static", 1.5, seed), motion, 1.5, config).static_std_deg.maxCoeff() / kSeeds;
  }
  return m;
}

// With the manoeuvre gate (the default settings) the zero-order filter's
// delay is what is left after its fading; the two jitter alike on a still head.
TEST(FaceKernel, ConstantVelocityLagsLessOnASteadyTurnForTheSameJitter) {
  const LagAndJitter zero = mean_lag_and_jitter(ft::MotionModel::kZeroOrder, ft::KernelConfig{});
  const LagAndJitter cv = mean_lag_and_jitter(ft::MotionModel::kConstantVelocity, ft::KernelConfig{});
  EXPECT_EQ(cv.lost_frames, 0);
  EXPECT_LE(cv.still_std_deg, 1.15 * zero.still_std_deg);
  ASSERT_GT(zero.ramp_lag_ms, 5.0);
  EXPECT_LT(std::abs(cv.ramp_lag_ms), 0.5 * zero.ramp_lag_ms);
}

// The same without the gate, where only the motion model follows the turn:
// zero-order rotation noise and constant-velocity acceleration noise of about
// the same still-head jitter (docs/kernel.md, the ungated trade-off).
TEST(FaceKernel, WithoutTheGateConstantVelocityStillLagsLessForTheSameJitter) {
  ft::KernelConfig zero_config, cv_config;
  zero_config.maneuver_gate_chi2 = cv_config.maneuver_gate_chi2 = 0;
  zero_config.rotation_rate_deg = kUngatedZeroRotationDeg;
  cv_config.rotation_accel_deg = kUngatedCvAccelDeg;
  const LagAndJitter zero = mean_lag_and_jitter(ft::MotionModel::kZeroOrder, zero_config);
  const LagAndJitter cv = mean_lag_and_jitter(ft::MotionModel::kConstantVelocity, cv_config);
  EXPECT_LE(cv.still_std_deg, 1.15 * zero.still_std_deg);
  ASSERT_GT(zero.ramp_lag_ms, 20.0);
  EXPECT_LT(std::abs(cv.ramp_lag_ms), 0.5 * zero.ramp_lag_ms);
}

// The adaptive fading fires on the step's frame and rarely on a still head;
// without it (the gate off) the same process noise lags the step badly.
TEST(FaceKernel, AdaptiveFadingFiresOnMotionNotOnNoise) {
  auto frames = sequence("step", 1.5);
  ft::KernelConfig config;
  config.fixed_sigma_px = 1.5;
  ft::FaceKernel kernel(basis(), config);
  int fired_still = 0;
  double fading_at_step = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    kernel.process(frames[k].input);
    const bool step = k > 0 && frames[k].rotation_deg[0] != frames[k - 1].rotation_deg[0];
    if (step) fading_at_step = kernel.last_pose_fading();
    else if (k < 110 && kernel.last_pose_fading() > 1.0) ++fired_still;
  }
  EXPECT_GT(fading_at_step, 100.0);
  EXPECT_LE(fired_still, 5);  // 1 % false alarms expected of ~110 still frames
  config.maneuver_gate_chi2 = 0;
  ft::KernelFigures off = figures(frames, ft::MotionModel::kZeroOrder, 1.5, config);
  EXPECT_GT(off.step_delay_ms, 1000);
}

// The paper's filter (alternating block updates, fixed fading) stays available.
TEST(FaceKernel, PaperFilterOptionTracksTheSweep) {
  ft::KernelFigures f =
      figures(sequence("sweep", 1.5), ft::MotionModel::kZeroOrder, 1.5, ft::KernelConfig::paper_filter());
  EXPECT_EQ(f.lost_frames, 0);
  for (int k = 0; k < 3; ++k) EXPECT_LT(f.pose_mae_deg[k], 2.0) << k;
}

// Registration ends when the shape has converged (docs/kernel.md), not after a
// fixed count: where every frame teaches (no view test), on a still head it
// flips after the test's window has filled and well before the 60-frame bound;
// reset_registration starts it again. (With the default view test a still
// teaches on its first frames only, and ends at the bound: the test below.)
TEST(FaceKernel, RegistersTheShapeWhenItConvergesAndResets) {
  auto frames = sequence("static", 1.0);
  ft::KernelConfig config;
  config.fixed_sigma_px = 1.0;
  config.registration_view_change_deg = 0;
  ft::FaceKernel kernel(basis(), config);
  int flipped = 0;
  for (int k = 0; k < 60 && flipped == 0; ++k)
    if (kernel.process(frames[static_cast<size_t>(k)].input).shape_registered) flipped = k + 1;
  EXPECT_GT(flipped, config.registration_window);  // not on the first frames
  EXPECT_LT(flipped, config.registration_frames);  // converged, not stopped by the bound
  EXPECT_EQ(kernel.registered_at_frame(), flipped);
  const int s0 = kernel.projection().layout().shape();
  const double frozen = kernel.filter().x()[s0];
  for (int k = flipped; k < flipped + 30; ++k) kernel.process(frames[static_cast<size_t>(k)].input);
  EXPECT_EQ(kernel.filter().x()[s0], frozen);  // frozen: no more shape updates
  kernel.reset_registration();
  EXPECT_FALSE(kernel.process(frames[flipped + 30].input).shape_registered);
  EXPECT_NE(kernel.filter().x()[s0], frozen);
  EXPECT_EQ(kernel.registered_at_frame(), 0);
}

// registration_view_change_deg (docs/kernel.md, "Registration"), here alone
// (no first frames teaching, no white share): a still head shows one view;
// after the frames on which the cold start's pose settles, its repeated
// landmarks teach the shape nothing new, and the registration ends at the
// bound with the shape those frames gave.
TEST(FaceKernel, WithNewViewsOnlyAStillHeadTeachesTheShapeOnlyWhileItsViewSettles) {
  auto frames = sequence("static", 1.0);
  ft::KernelConfig config;
  config.fixed_sigma_px = 1.0;
  config.registration_view_change_deg = 2.0;
  config.registration_first_frames_teach = 0;
  config.repeated_view_white_fraction = 0;
  ft::FaceKernel kernel(basis(), config);
  for (int k = 0; k < 60; ++k) ASSERT_TRUE(kernel.process(frames[static_cast<size_t>(k)].input).tracking) << k;
  EXPECT_GE(kernel.shape_teaching_frames(), 1);
  EXPECT_LE(kernel.shape_teaching_frames(), 10);
  EXPECT_EQ(kernel.registered_at_frame(), config.registration_frames);
  // A turning head teaches on most frames (the synthetic sweep's turn starts at 2 s).
  ft::FaceKernel turning(basis(), config);
  auto sweep = sequence("sweep", 1.0);
  for (int k = 60; k < 90; ++k) turning.process(sweep[static_cast<size_t>(k)].input);
  EXPECT_GT(turning.shape_teaching_frames(), 10);
}

// A real face's annotated points (LFPW), shown as a still and then turned in the
// image plane about the principal point (the camera rolling): the points do not
// match Candide-3 exactly, and when every frame teaches the shape (the default
// before W10) the repeated mismatch trades against the pose, which walks for
// seconds (docs/kernel.md, "Registration"). With registration_view_change_deg
// the pose holds, and the turn, which does not change the line of sight,
// teaches no new view.
TEST(FaceKernel, WithNewViewsOnlyARealStillFacesPoseHoldsAndAnImageTurnTeachesNoNewView) {
  constexpr double kNewViewDeg = 2.0;
  const std::string face = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";
  const cv::Mat image = cv::imread(face + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const ft::Shape pts = ft::read_pts(face + ".pts");
  auto input_turned_by = [&](double deg, int k) {
    ft::KernelInput in;
    in.image_width = image.cols;
    in.image_height = image.rows;
    in.timestamp_us = 1000000 + 33333LL * k;
    const double a = deg * M_PI / 180.0, cx = 0.5 * (image.cols - 1), cy = 0.5 * (image.rows - 1);
    for (size_t i = 0; i < pts.size(); ++i) {
      const double x = pts[i].x - cx, y = pts[i].y - cy;
      in.points[i] = {static_cast<float>(cx + std::cos(a) * x - std::sin(a) * y),
                      static_cast<float>(cy + std::sin(a) * x + std::cos(a) * y)};
    }
    return in;
  };
  auto drift_with = [&](const ft::KernelConfig& config) {
    ft::FaceKernel kernel(basis(), config);
    Eigen::Matrix3d at_1s;
    for (int k = 0; k < 150; ++k) {
      const ft::KernelResult r = kernel.process(input_turned_by(0, k));
      EXPECT_TRUE(r.tracking) << k << " " << r.lost_reason;
      if (k == 29) at_1s = ft::head_rotation(r.rotation_deg * M_PI / 180.0);
      if (k == 149) return Eigen::AngleAxisd(at_1s.transpose() * ft::head_rotation(r.rotation_deg * M_PI / 180.0)).angle() * 180.0 / M_PI;
    }
    return 0.0;
  };
  auto drift_deg = [&](double view_change_deg, double white_fraction) {
    ft::KernelConfig config;
    config.registration_view_change_deg = view_change_deg;
    config.repeated_view_white_fraction = white_fraction;
    config.registration_first_frames_teach = 0;
    return drift_with(config);
  };
  const double every_frame = drift_deg(0, 0), new_views = drift_deg(kNewViewDeg, 0);
  // The default (the first 10 frames teach, then new views and the measured
  // white share: pose_cv.txt, twenty-second round) holds the pose as well.
  EXPECT_LT(drift_with(ft::KernelConfig{}), 0.5);
  EXPECT_LT(new_views, 0.5);
  EXPECT_GT(every_frame, 2.0 * new_views);  // what counting every frame did to the same face
  // The measured white share finds these repeated points' errors repeating.
  EXPECT_LT(drift_deg(kNewViewDeg, -1), 0.5);

  ft::KernelConfig config;
  config.registration_view_change_deg = kNewViewDeg;
  ft::FaceKernel kernel(basis(), config);
  for (int k = 0; k < 30; ++k) kernel.process(input_turned_by(0, k));
  const int still_views = kernel.shape_teaching_frames();
  for (int k = 30; k < 60; ++k) ASSERT_TRUE(kernel.process(input_turned_by(k - 30, k)).tracking);
  EXPECT_EQ(kernel.shape_teaching_frames(), still_views);
}

// repeated_view_white_fraction < 0: the white share of the landmark errors is
// measured. A synthetic still's errors are white (new noise every frame), so its
// repeated view keeps teaching the shape on every frame; with a share of 0 it
// teaches only while the view settles.
TEST(FaceKernel, AMeasuredWhiteShareKeepsAStillsWhiteErrorsTeachingTheShape) {
  auto frames = sequence("static", 1.0);
  auto shape_change = [&](double white_fraction) {
    ft::KernelConfig config;
    config.fixed_sigma_px = 1.0;
    config.registration_view_change_deg = 2.0;
    config.repeated_view_white_fraction = white_fraction;
    ft::FaceKernel kernel(basis(), config);
    const int s0 = kernel.projection().layout().shape();
    Eigen::VectorXd at_20;
    for (int k = 0; k < 50; ++k) {
      kernel.process(frames[static_cast<size_t>(k)].input);
      if (k == 19) at_20 = kernel.filter().x().segment(s0, kernel.projection().layout().shape_count);
    }
    EXPECT_FALSE(kernel.shape_registered());
    return (kernel.filter().x().segment(s0, kernel.projection().layout().shape_count) - at_20).norm();
  };
  EXPECT_EQ(shape_change(0), 0.0);
  EXPECT_GT(shape_change(-1), 1e-3);
}

// A shape that keeps changing (two people alternating every 5 frames) never
// passes the convergence test: registration stops only at the bound.
TEST(FaceKernel, RegistrationOfAShapeThatKeepsChangingStopsAtTheBound) {
  auto a = sequence("static", 1.0, 5), b = sequence("static", 1.0, 6);
  ft::KernelConfig config;
  config.fixed_sigma_px = 1.0;
  config.registration_frames = 60;
  ft::FaceKernel kernel(basis(), config);
  for (size_t k = 0; k < 60; ++k) {
    ft::KernelResult r = kernel.process((k / 5) % 2 ? b[k].input : a[k].input);
    ASSERT_TRUE(r.tracking) << k << " " << r.lost_reason;
    EXPECT_EQ(r.shape_registered, k == 59) << k;
  }
  EXPECT_EQ(kernel.registered_at_frame(), 60);
}

TEST(FaceKernel, RefusesTimestampsThatDoNotIncrease) {
  auto frames = sequence("static", 1.0);
  ft::FaceKernel kernel(basis(), ft::KernelConfig{});
  kernel.process(frames[5].input);
  for (size_t k : {size_t(5), size_t(4)}) {
    try {
      kernel.process(frames[k].input);
      FAIL() << "accepted a repeated/backwards timestamp";
    } catch (const ft::Error& e) {
      EXPECT_EQ(e.status(), ft::Status::kInvalidArgument);
    }
  }
  EXPECT_TRUE(kernel.process(frames[6].input).tracking);  // and goes on afterwards
}

TEST(FaceKernel, BadLandmarksLoseTrackingGracefully) {
  auto frames = sequence("static", 1.0);
  ft::FaceKernel kernel(basis(), ft::KernelConfig{});
  ASSERT_TRUE(kernel.process(frames[0].input).tracking);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  struct Case { const char* what; std::function<void(ft::KernelInput&)> spoil; };
  const Case cases[] = {
      {"all NaN", [&](ft::KernelInput& in) { for (auto& p : in.points) p = {nan, nan}; }},
      {"Inf and NaN mixed", [&](ft::KernelInput& in) { for (size_t i = 0; i < 68; ++i) in.points[i][i % 2] = i % 3 ? inf : nan; }},
      {"outside the image", [&](ft::KernelInput& in) { for (auto& p : in.points) p[0] += 2000; }},
      {"too few points", [&](ft::KernelInput& in) { for (size_t i = 10; i < 68; ++i) in.points[i] = {nan, nan}; }},
      {"collinear", [&](ft::KernelInput& in) { for (size_t i = 0; i < 68; ++i) in.points[i] = {100.0f + static_cast<float>(i), 200.0f + 0.5f * static_cast<float>(i)}; }},
      {"a single point", [&](ft::KernelInput& in) { for (auto& p : in.points) p = {320, 240}; }},
      {"not a face", [&](ft::KernelInput& in) { for (size_t i = 0; i < 68; ++i) in.points[i] = {static_cast<float>(50 + (i * 37) % 500), static_cast<float>(40 + (i * 91) % 400)}; }},
  };
  size_t k = 1;
  for (const Case& c : cases) {
    ft::KernelInput in = frames[k++].input;
    c.spoil(in);
    ft::KernelResult r = kernel.process(in);
    EXPECT_FALSE(r.tracking) << c.what;
    expect_all_finite_or_zero(r);
    // A good frame afterwards is tracked again.
    r = kernel.process(frames[k++].input);
    EXPECT_TRUE(r.tracking) << "after " << c.what << ": " << r.lost_reason;
    expect_all_finite_or_zero(r);
  }
}

TEST(FaceKernel, MissingPointsAreToleratedAndTheRobustOptionResistsOutliers) {
  auto frames = sequence("static", 1.0);
  for (int robust : {0, 1}) {
    ft::KernelConfig config;
    config.robust_landmarks = robust != 0;
    config.fixed_sigma_px = 1.0;
    ft::FaceKernel kernel(basis(), config);
    ft::KernelResult r;
    for (size_t k = 0; k < 150; ++k) {
      ft::KernelInput in = frames[k].input;
      in.points[k % 68] = {std::numeric_limits<float>::quiet_NaN(), 0};
      if (k >= 60) {  // five landmarks thrown 25 px off
        for (size_t i : {size_t(30), size_t(8), size_t(48), size_t(19), size_t(45)}) in.points[i][0] += 25;
      }
      r = kernel.process(in);
      ASSERT_TRUE(r.tracking) << k << " " << r.lost_reason;
    }
    double yaw_error = std::abs(r.rotation_deg[0] - frames[149].rotation_deg[0]);
    if (robust) {
      EXPECT_LT(yaw_error, 1.5);
    } else {
      EXPECT_TRUE(std::isfinite(yaw_error));
    }
  }
}

TEST(PushLandmarks, RunsTheKernelThroughTheCAbi) {
  ft_tracker* t = nullptr;
  ASSERT_EQ(ft_create(nullptr, &t), FT_OK) << ft_last_error();
  auto frames = sequence("static", 1.0);
  ft_landmarks lm;
  ft_landmarks_init(&lm);
  ft_state s;
  s.struct_size = sizeof(s);
  ASSERT_EQ(ft_get_state(t, &s), FT_OK);
  EXPECT_EQ(s.tracking, FT_TRACKING_NONE);
  for (size_t k = 0; k < 70; ++k) {
    for (int i = 0; i < 68; ++i) {
      lm.points[i][0] = frames[k].input.points[static_cast<size_t>(i)][0];
      lm.points[i][1] = frames[k].input.points[static_cast<size_t>(i)][1];
    }
    lm.points[3][0] = NAN;  // one missing point
    lm.image_width = 640;
    lm.image_height = 480;
    lm.timestamp_us = frames[k].input.timestamp_us;
    ASSERT_EQ(ft_push_landmarks(t, &lm), FT_OK) << ft_tracker_error(t);
  }
  ASSERT_EQ(ft_get_state(t, &s), FT_OK);
  EXPECT_EQ(s.tracking, FT_TRACKING_TRACKING);
  EXPECT_EQ(s.shape_registered, 1);
  EXPECT_EQ(s.frame_index, 70u);
  EXPECT_NEAR(s.rotation_deg[0], 10.0, 1.5);
  EXPECT_NEAR(s.rotation_deg[1], -5.0, 1.5);
  EXPECT_NEAR(s.rotation_deg[2], 3.0, 1.0);
  EXPECT_GT(s.translation_mm[2], 300);
  EXPECT_GT(s.rotation_std_deg[0], 0);
  EXPECT_GT(s.eyelid_mm[0], 3);
  EXPECT_GT(s.mouth_width_mm, 30);
  EXPECT_TRUE(std::isfinite(s.landmarks[3][0]));  // the missing point comes from the model
  EXPECT_NEAR(s.quaternion[0] * s.quaternion[0] + s.quaternion[1] * s.quaternion[1] +
              s.quaternion[2] * s.quaternion[2] + s.quaternion[3] * s.quaternion[3], 1.0, 1e-5);
  // A repeated timestamp is refused and the state stays as it was.
  EXPECT_EQ(ft_push_landmarks(t, &lm), FT_ERR_INVALID_ARGUMENT);
  // Garbage is a tracking loss with zero pose fields, not an error.
  for (auto& p : lm.points) p[0] = p[1] = NAN;
  lm.timestamp_us += 33333;
  ASSERT_EQ(ft_push_landmarks(t, &lm), FT_OK);
  ASSERT_EQ(ft_get_state(t, &s), FT_OK);
  EXPECT_EQ(s.tracking, FT_TRACKING_SEARCHING);
  EXPECT_EQ(s.rotation_deg[0], 0.0f);
  EXPECT_EQ(s.translation_mm[2], 0.0f);
  ASSERT_EQ(ft_reset_registration(t), FT_OK);
  ASSERT_EQ(ft_reset(t), FT_OK);
  ft_destroy(t);
}

TEST(LandmarkNoise, WoodburySolveMatchesTheDenseFactorisation) {
  // The maneuver test's (D + H P H^T)^-1 X, against an m x m LDLT; P of full
  // rank, singular (a frozen block) and empty.
  for (const int rank : {20, 12, 0}) {
    const int m = 136, k = 20;
    Eigen::VectorXd d = Eigen::VectorXd::Random(m).cwiseAbs().array() + 0.5;
    Eigen::MatrixXd H = Eigen::MatrixXd::Random(m, rank == 0 ? 0 : k) * 30.0;
    Eigen::MatrixXd P(H.cols(), H.cols());
    if (rank > 0) {
      Eigen::MatrixXd A = Eigen::MatrixXd::Random(k, rank) * 0.1;
      P = A * A.transpose();
    }
    Eigen::MatrixXd X = Eigen::MatrixXd::Random(m, 6);
    Eigen::MatrixXd N = H * P * H.transpose();
    N.diagonal() += d;
    const Eigen::MatrixXd expected = N.ldlt().solve(X);
    const Eigen::MatrixXd got = ft::solve_landmark_noise(d, H, P, X);
    EXPECT_LT((got - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff()) << "rank " << rank;
  }
}

}  // namespace

// The landmark stage's visibility mask: a point marked hidden is left out of
// the update exactly as a missing one, whatever its coordinates say.
TEST(FaceKernel, HiddenPointsAreLeftOutLikeMissingOnes) {
  const std::vector<ft::SyntheticFrame> frames = sequence("sweep", 0.5);
  ft::FaceKernel hidden_kernel(basis(), ft::KernelConfig{}), missing_kernel(basis(), ft::KernelConfig{});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t k = 0; k < 20; ++k) {
    ft::KernelInput hidden = frames[k].input, missing = frames[k].input;
    for (size_t i : {0u, 1u, 2u, 3u, 4u, 17u, 36u}) {
      hidden.points[i][0] += 40.0f;  // a far-off guess where the head hides the point
      hidden.hidden[i] = true;
      missing.points[i] = {nan, nan};
    }
    ft::KernelResult a = hidden_kernel.process(hidden), b = missing_kernel.process(missing);
    ASSERT_EQ(a.tracking, b.tracking) << "frame " << k;
    EXPECT_EQ((a.rotation_deg - b.rotation_deg).norm(), 0.0) << "frame " << k;
    EXPECT_EQ((a.translation_mm - b.translation_mm).norm(), 0.0) << "frame " << k;
  }
  // Hidden points count as unusable: too few visible ones lose the face.
  ft::FaceKernel kernel(basis(), ft::KernelConfig{});
  ft::KernelInput in = frames[0].input;
  for (size_t i = 10; i < 68; ++i) in.hidden[i] = true;
  EXPECT_FALSE(kernel.process(in).tracking);
}

// The landmark source's level reference turns only the reported head frame: on the
// same landmarks, Rx(b) in the head frame lowers a level, unturned head's pitch by b
// (and is the exact head-frame composition when the head is turned), and the fit,
// its translation and its projected landmarks are those of b = 0.
// The static scenario's first 30 frames through a plain kernel (first) and one
// with a level reference (second).
std::pair<ft::KernelResult, ft::KernelResult> plain_and_levelled(double level_deg, double gain) {
  const std::vector<ft::SyntheticFrame> frames = sequence("static", 0.5);
  ft::FaceKernel plain(basis(), ft::KernelConfig{}), levelled(basis(), ft::KernelConfig{});
  levelled.set_level_pitch_deg(level_deg, false, gain);
  std::pair<ft::KernelResult, ft::KernelResult> out;
  for (size_t k = 0; k < 30; ++k) {
    out.first = plain.process(frames[k].input);
    out.second = levelled.process(frames[k].input);
  }
  return out;
}

TEST(FaceKernel, TheLevelReferenceTurnsOnlyTheReportedHeadFrame) {
  constexpr double kLevelDeg = 4.0;
  const auto [a, b] = plain_and_levelled(kLevelDeg, 0.0);
  ASSERT_TRUE(a.tracking && b.tracking);
  EXPECT_EQ((a.translation_mm - b.translation_mm).norm(), 0.0);
  EXPECT_EQ((a.projected_landmarks - b.projected_landmarks).norm(), 0.0);
  const Eigen::Matrix3d expected =
      ft::head_rotation(a.rotation_deg * M_PI / 180.0) * Eigen::AngleAxisd(kLevelDeg * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((ft::head_rotation(b.rotation_deg * M_PI / 180.0) - expected).norm(), 1e-9);
  const Eigen::Quaterniond q(b.quaternion[0], b.quaternion[1], b.quaternion[2], b.quaternion[3]);
  EXPECT_LT((q.toRotationMatrix() - expected).norm(), 1e-9);
  // The static scenario's head is turned (yaw 10, pitch -5, roll 3): pitch moves by about b.
  EXPECT_NEAR(b.rotation_deg[1], a.rotation_deg[1] - kLevelDeg, 0.3);
}

// The level reference's gain: Rx(gain x the head's pitch away from the line of
// sight) in the head frame, so a pitched head's reported pitch is widened by
// (1 - gain) and its std with it; the fit itself does not move.
TEST(FaceKernel, TheLevelGainWidensTheReportedPitchAboutTheLineOfSight) {
  constexpr double kGain = -0.5;
  const auto [a, b] = plain_and_levelled(0.0, kGain);
  ASSERT_TRUE(a.tracking && b.tracking);
  EXPECT_EQ((a.projected_landmarks - b.projected_landmarks).norm(), 0.0);
  const Eigen::Matrix3d fitted = ft::head_rotation(a.rotation_deg * M_PI / 180.0);
  // The line of sight in the head frame, the head's roll undone: its pitch away from it.
  const Eigen::Vector3d sight = Eigen::AngleAxisd(a.rotation_deg[2] * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
                                (fitted.transpose() * (-a.translation_mm).normalized());
  const double away = std::atan2(-sight.y(), sight.z());
  const Eigen::Matrix3d expected = fitted * Eigen::AngleAxisd(kGain * away, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((ft::head_rotation(b.rotation_deg * M_PI / 180.0) - expected).norm(), 1e-9);
  // Pitch -5 near the image centre: about 1.5 x -5 reported.
  EXPECT_NEAR(b.rotation_deg[1], (1.0 - kGain) * a.rotation_deg[1], 0.5);
  EXPECT_NEAR(b.rotation_std_deg[1], (1.0 - kGain) * a.rotation_std_deg[1], 1e-12);
  EXPECT_EQ(b.rotation_std_deg[0], a.rotation_std_deg[0]);
}

namespace {

// A landmark source whose points follow a geometry of their own: the shipped
// table with the nose and mouth points moved forward and the brows up (model
// units), so a kernel on the shared table alone misreads the head's pitch.
Eigen::Matrix3Xd source_offset() {
  Eigen::Matrix3Xd d = Eigen::Matrix3Xd::Zero(3, ft::kLandmarkCount);
  for (int i = 27; i <= 35; ++i) d(2, i) = 0.12;  // nose
  for (int i = 48; i <= 67; ++i) d(2, i) = 0.06;  // mouth
  for (int i = 17; i <= 26; ++i) d(1, i) = 0.05;  // brows
  return d;
}

const ft::FaceBasis& source_basis() {
  const Eigen::Map<const Eigen::Matrix3Xd> shared(basis().landmark_mean().data(), 3, ft::kLandmarkCount);
  static const ft::FaceBasis b(ft::load_candide3(kModelPath), Eigen::Matrix3Xd(shared + source_offset()));
  return b;
}

ft::KernelResult last_of(ft::FaceKernel& kernel, const std::vector<ft::SyntheticFrame>& frames, size_t count) {
  ft::KernelResult r;
  for (size_t k = 0; k < count; ++k) r = kernel.process(frames[k].input);
  return r;
}

}  // namespace

// Near frontal, the source's own geometry (the shared table plus the offset) is
// what the kernel fits: a head drawn with that geometry reads as a kernel built
// on it reads it, and not as the shared table alone does.
TEST(FaceKernel, TheSourceGeometryFitsNearFrontalHeadsWithTheSourcesTable) {
  ft::SyntheticSpec spec;
  spec.scenario = "static";  // yaw 10, pitch -5, roll 3: below the 20 degrees of full weight
  spec.noise_px = 0.3;
  const std::vector<ft::SyntheticFrame> frames = ft::make_synthetic_sequence(source_basis(), spec);
  ft::FaceKernel shared(basis(), ft::KernelConfig{}), with_source(basis(), ft::KernelConfig{}),
      own(source_basis(), ft::KernelConfig{});
  with_source.set_source_geometry(source_offset(), 20.0, 35.0);
  const ft::KernelResult a = last_of(shared, frames, 60), b = last_of(with_source, frames, 60),
                         c = last_of(own, frames, 60);
  ASSERT_TRUE(a.tracking && b.tracking && c.tracking);
  const Eigen::Vector3d truth = frames[59].rotation_deg;
  EXPECT_LT((b.rotation_deg - c.rotation_deg).norm(), 0.05);
  EXPECT_LT((b.rotation_deg - truth).norm(), 0.5 * (a.rotation_deg - truth).norm());
}

// Turned beyond zero_from_deg the offset has no weight: a head drawn with the
// shared table reads nearly as the shared kernel reads it (only the cold
// start's PnP, which takes the head as frontal, saw the offset), far closer
// than with the offset at full weight there.
TEST(FaceKernel, TheSourceGeometryFadesOutAsTheHeadTurns) {
  ft::SyntheticSpec spec;
  spec.scenario = "ramp";  // still at yaw -36 for 2 s
  spec.noise_px = 0.3;
  const std::vector<ft::SyntheticFrame> frames = ft::make_synthetic_sequence(basis(), spec);
  ft::FaceKernel shared(basis(), ft::KernelConfig{}), faded(basis(), ft::KernelConfig{}), full(basis(), ft::KernelConfig{});
  faded.set_source_geometry(source_offset(), 20.0, 35.0);
  full.set_source_geometry(source_offset(), 80.0, 90.0);
  const ft::KernelResult a = last_of(shared, frames, 60), b = last_of(faded, frames, 60), c = last_of(full, frames, 60);
  ASSERT_TRUE(a.tracking && b.tracking && c.tracking);
  const double faded_moves = (b.rotation_deg - a.rotation_deg).norm(), full_moves = (c.rotation_deg - a.rotation_deg).norm();
  EXPECT_GT(full_moves, 1.0);
  EXPECT_LT(faded_moves, 0.1 * full_moves);
}
