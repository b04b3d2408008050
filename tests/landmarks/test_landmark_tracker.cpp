// The landmark stage with the shipped model on a real face: detection, then
// tracking mode re-using the previous shape (no detector run), loss on a blank
// frame, reset; a tilted head found by the tilted search; and the accuracy of
// a single fit against the annotation.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../detect/turned_face.h"
#include "landmarks/landmark_tracker.h"
#include "landmarks/view_fit.h"
#include "landmarks/pts_io.h"
#include "landmarks/shape_prior.h"

namespace {

const std::string kFace = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";

std::shared_ptr<const ft::SdmModel> shipped_model() {
  static auto model = std::make_shared<const ft::SdmModel>(
      ft::load_model(std::string(FT_SOURCE_DIR) + "/models/" + ft::kDefaultLandmarkModel));
  return model;
}

ft::LandmarkTracker make_tracker() {
  auto model = shipped_model();
  return ft::LandmarkTracker(model, ft::detector_options_for(*model, nullptr, 60), 0.5f);
}

cv::Mat face_image() {
  cv::Mat img = cv::imread(kFace + ".jpg", cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(img.empty()) << kFace;
  return img;
}

std::vector<cv::Rect> detected_boxes(const ft::SdmModel& model, const cv::Mat& img) {
  ft::FaceDetector detector(ft::detector_options_for(model, nullptr, 60));
  return detector.detect(img);
}

TEST(LandmarkTracker, DetectsThenTracksFromThePreviousShape) {
  ft::LandmarkTracker tracker = make_tracker();
  cv::Mat img = face_image();
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  ft::LandmarkResult first = tracker.process(img);
  ASSERT_TRUE(first.found);
  EXPECT_TRUE(first.detected);
  EXPECT_GE(first.confidence, 0.5f);
  EXPECT_LT(ft::nme(first.points, truth), 0.08f);

  // Same face moved by a few pixels: tracking mode starts from the previous
  // shape, the detector does not run, and the points follow the motion.
  cv::Mat moved;
  cv::Matx23f shift(1, 0, 6, 0, 1, -4);
  cv::warpAffine(img, moved, shift, img.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  ft::LandmarkResult second = tracker.process(moved);
  ASSERT_TRUE(second.found);
  EXPECT_FALSE(second.detected);
  EXPECT_TRUE(tracker.tracking());
  ft::Shape truth_moved = truth;
  for (auto& p : truth_moved) p += cv::Point2f(6, -4);
  EXPECT_LT(ft::nme(second.points, truth_moved), 0.08f);
}

TEST(LandmarkTracker, LosesTheFaceOnABlankFrameAndDetectsAfterReset) {
  ft::LandmarkTracker tracker = make_tracker();
  cv::Mat img = face_image();
  ASSERT_TRUE(tracker.process(img).found);
  cv::Mat blank(img.size(), CV_8UC1, cv::Scalar(128));
  ft::LandmarkResult lost = tracker.process(blank);
  EXPECT_FALSE(lost.found);
  EXPECT_TRUE(lost.detected);  // confidence fell, so the detector searched
  EXPECT_EQ(lost.confidence, 0.0f);
  for (const auto& p : lost.points) EXPECT_EQ(p, cv::Point2f(0, 0));
  EXPECT_FALSE(tracker.tracking());

  ft::LandmarkResult back = tracker.process(img);
  if (!back.found) back = tracker.process(img);
  ASSERT_TRUE(back.found);
  tracker.reset();
  EXPECT_FALSE(tracker.tracking());
  EXPECT_TRUE(tracker.process(img).detected);
}

// Frames that need a detection search upright, tilted one way, upright, tilted
// the other way: a head tilted by 30 degrees, which the upright search misses,
// is found on the second frame (tilted clockwise on screen) or the fourth.
TEST(LandmarkTracker, FindsAHeadTiltedBy30DegreesWithinFourFrames) {
  for (float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign > 0 ? "tilted clockwise on screen" : "tilted anticlockwise on screen");
    auto [img, truth] = ft::test::turned_test_face(sign * 0.5235988f);
    ASSERT_FALSE(img.empty());
    ft::LandmarkTracker tracker = make_tracker();
    const int expected_frame = sign > 0 ? 2 : 4;
    for (int frame = 1; frame <= 4; ++frame) {
      ft::LandmarkResult r = tracker.process(img);
      EXPECT_TRUE(r.detected);
      if (frame < expected_frame) {
        EXPECT_FALSE(r.found) << "frame " << frame;
        continue;
      }
      ASSERT_TRUE(r.found) << "frame " << frame;
      EXPECT_LT(ft::nme(r.points, truth), 0.08f);
      break;
    }
    // Tracking mode follows it from there, without the detector.
    ft::LandmarkResult next = tracker.process(img);
    ASSERT_TRUE(next.found);
    EXPECT_FALSE(next.detected);
    EXPECT_LT(ft::nme(next.points, truth), 0.08f);
  }
}

// Two views when tracking: every frame's fit is refined by the mirrored view.
// The detection is detection mode's fit of the box (fit_first_accepted) with the
// mirrored view on top; a tracked frame's fit is refined exactly as
// mirror_refine() refines the one-view tracker's fit, and the detector does not run.
TEST(LandmarkTracker, TwoViewsWhenTrackingAddTheMirroredViewToEveryFrame) {
  auto model = shipped_model();
  const ft::DetectorOptions options = ft::detector_options_for(*model, nullptr, 60);
  ft::LandmarkTracker one(model, options, 0.5f, 1);
  ft::LandmarkTracker two(model, options, 0.5f, 2);
  cv::Mat img = face_image();
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  ft::LandmarkResult first_one = one.process(img), first_two = two.process(img);
  ASSERT_TRUE(first_one.found && first_two.found);
  EXPECT_TRUE(first_one.detected && first_two.detected);
  ft::SdmRegressor regressor(model);
  ft::FaceDetector detector(options);
  const std::vector<cv::Rect> boxes = detector.detect(img);
  ft::BoxFitMode both;
  both.mirror_stages = ft::SdmRegressor::kAllStages;
  ft::DetectionFit by_hand_one = ft::fit_first_accepted(regressor, img, boxes, 0.5f);
  ft::DetectionFit by_hand_two = ft::fit_first_accepted(regressor, img, boxes, 0.5f, ft::kMaxDetectionCandidates, both);
  ASSERT_TRUE(by_hand_one.accepted && by_hand_two.accepted);
  EXPECT_EQ(first_one.points, by_hand_one.accepted->shape);
  EXPECT_EQ(first_two.points, by_hand_two.accepted->shape);
  EXPECT_NE(first_one.points, first_two.points);
  ft::LandmarkResult tracked_one = one.process(img), tracked_two = two.process(img);
  ASSERT_TRUE(tracked_one.found && tracked_two.found);
  EXPECT_FALSE(tracked_two.detected);
  EXPECT_NE(tracked_one.points, tracked_two.points);
  EXPECT_LT(ft::nme(tracked_two.points, truth), 0.08f);
  // The same as refining the one-view fit by hand (from the tracking start, which keeps
  // the previous shape's kTrackingStartModes largest modes).
  ft::FitResult fit = regressor.fit(img, ft::tracking_start(*model, first_two.points, ft::kTrackingStartModes));
  ft::FitResult refined = regressor.mirror_refine(img, fit);
  for (int i = 0; i < ft::kShapePoints; ++i) {
    EXPECT_FLOAT_EQ(tracked_two.points[i].x, refined.shape[i].x);
    EXPECT_FLOAT_EQ(tracked_two.points[i].y, refined.shape[i].y);
  }
}

// Detection mode's fit of a box: its first stages from the box, then the whole
// cascade from the reference aligned to where they led, step by step from the
// public pieces. 0 lead stages is the cascade from the box alone; more than T
// is T. On the test face the restarted fit stays on the face.
// Two fits are the same: shapes, cascade shapes and confidence all equal.
bool same_fit(const ft::FitResult& a, const ft::FitResult& b) {
  return a.shape == b.shape && a.cascade_shape == b.cascade_shape && a.confidence == b.confidence;
}

// Stages [first, end) of `model` by hand on a prepared region: describe,
// project, update (the shipped model may apply its prior between stages), then
// the prior on the final shape and the confidence on the last stage's features.
ft::FitResult stages_by_hand(const ft::SdmModel& model, const ft::PreparedFace& face, ft::Shape shape, size_t first,
                             size_t end) {
  ft::FeatureScratch scratch;
  std::vector<float> descriptors(static_cast<size_t>(ft::kShapePoints) * ft::kDescriptorSize), phi;
  for (size_t t = first; t < end; ++t) {
    const ft::SdmStage& stage = model.stages[t];
    phi.assign(static_cast<size_t>(stage.feature_size()), 0.0f);
    ft::StageInput in = ft::describe_shape(face, shape, stage.frame, stage.cell, stage.norm, scratch, descriptors.data());
    ft::project_descriptors(stage, descriptors.data(), phi.data());
    shape = ft::between_stages(model, t + 1 < model.stages.size(), ft::apply_stage(stage, in, phi.data()));
  }
  ft::FitResult r;
  r.cascade_shape = shape;
  r.shape = model.shape_prior.apply(shape);
  r.confidence = ft::confidence_of(model.confidence, phi.data());
  return r;
}

TEST(LandmarkTracker, DetectionModeRestartsTheCascadeFromTheAlignedReference) {
  auto model = shipped_model();
  ft::SdmRegressor regressor(model);
  cv::Mat img = face_image();
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  const std::vector<cv::Rect> boxes = detected_boxes(*model, img);
  ASSERT_FALSE(boxes.empty());
  const ft::Shape start = ft::shape_in_box(model->box_shape, cv::Rect2f(boxes[0]));
  // The stages by hand on the region prepared once for the box's start.
  ft::PreparedFace face = ft::prepare_face(img, start, model->frame);
  auto by_hand = [&](const ft::Shape& shape, size_t first, size_t end) {
    return stages_by_hand(*model, face, shape, first, end);
  };
  const size_t stage_count = model->stages.size();
  const ft::Shape placed = by_hand(start, 0, 1).cascade_shape;
  const ft::Shape restart = ft::aligned_reference(model->frame, placed);
  ft::FitResult expected = by_hand(restart, 0, stage_count);
  ft::FitResult restarted = regressor.fit_restarted(img, start, 1);
  EXPECT_TRUE(same_fit(restarted, expected));
  EXPECT_TRUE(same_fit(regressor.fit_restarted(img, start, 0), regressor.fit(img, start)));
  EXPECT_TRUE(same_fit(regressor.fit_restarted(img, start, -2), regressor.fit(img, start)));
  const int stages = static_cast<int>(model->stages.size());
  EXPECT_TRUE(same_fit(regressor.fit_restarted(img, start, stages + 3), regressor.fit_restarted(img, start, stages)));
  EXPECT_FALSE(same_fit(restarted, regressor.fit(img, start)));
  EXPECT_LT(ft::nme(restarted.shape, truth), 0.08f);
  EXPECT_GT(restarted.confidence, 0.5f);
  // Detection mode's default is one lead stage, without the mirrored view.
  ft::DetectionFit detection = ft::fit_first_accepted(regressor, img, boxes, 0.5f);
  ASSERT_TRUE(detection.accepted);
  EXPECT_TRUE(same_fit(*detection.accepted, restarted));
}

// With a detection lead in the model, detection mode places the box's start
// with it (its points' descriptors only, no shape prior), then restarts the
// cascade as before; --model-lead 0 keeps the first stage as the lead. The
// lead here is the shipped first stage cut to its rows of eight points.
TEST(LandmarkTracker, DetectionModePlacesTheBoxWithTheModelsLead) {
  auto shipped = shipped_model();
  auto with_lead = std::make_shared<ft::SdmModel>(*shipped);
  ft::SdmStage lead = shipped->stages[0];
  lead.points = {8, 30, 36, 39, 42, 45, 48, 54};
  const int dims = lead.dims();
  decltype(lead.weights) rows(static_cast<Eigen::Index>(lead.points.size()) * dims, lead.rank());
  for (size_t k = 0; k < lead.points.size(); ++k)
    rows.middleRows(static_cast<Eigen::Index>(k) * dims, dims) = lead.weights.middleRows(lead.points[k] * dims, dims);
  lead.weights = rows;
  ASSERT_TRUE(ft::pack_half_weights(lead));
  with_lead->lead = lead;
  ft::SdmRegressor plain(shipped), led(with_lead);
  cv::Mat img = face_image();
  const std::vector<cv::Rect> boxes = detected_boxes(*shipped, img);
  ASSERT_FALSE(boxes.empty());
  const ft::Shape start = ft::shape_in_box(shipped->box_shape, cv::Rect2f(boxes[0]));
  // The lead by hand on the prepared region, then the cascade from the reference aligned to it.
  ft::PreparedFace face = ft::prepare_face(img, start, shipped->frame);
  ft::FeatureScratch scratch;
  std::vector<float> descriptors(static_cast<size_t>(ft::kShapePoints) * ft::kDescriptorSize);
  std::vector<float> phi(static_cast<size_t>(lead.feature_size()));
  ft::StageInput in =
      ft::describe_shape(face, start, lead.frame, lead.cell, lead.norm, scratch, descriptors.data(), lead.points);
  ft::project_descriptors(lead, descriptors.data(), phi.data());
  const ft::Shape placed = ft::apply_stage(lead, in, phi.data());
  const ft::FitResult by_lead = led.fit_restarted(img, start, 1);
  const size_t stage_count = shipped->stages.size();
  EXPECT_TRUE(same_fit(by_lead, stages_by_hand(*shipped, face, ft::aligned_reference(shipped->frame, placed), 0, stage_count)));
  EXPECT_FALSE(same_fit(by_lead, plain.fit_restarted(img, start, 1)));
  EXPECT_TRUE(same_fit(led.fit_restarted(img, start, 1, false), plain.fit_restarted(img, start, 1)));
  EXPECT_TRUE(same_fit(led.fit_restarted(img, start, 0), plain.fit(img, start)));
  EXPECT_LT(ft::nme(by_lead.shape, ft::read_pts(kFace + ".pts")), 0.08f);
  // The tracker's detection mode takes the lead by default.
  ft::DetectionFit detection = ft::fit_first_accepted(led, img, boxes, 0.5f);
  ASSERT_TRUE(detection.accepted);
  EXPECT_TRUE(same_fit(*detection.accepted, by_lead));
}

TEST(LandmarkTracker, ConfidenceSeparatesFaceFromMisplacedShape) {
  auto model = shipped_model();
  ft::SdmRegressor regressor(model);
  cv::Mat img = face_image();
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  ft::FitResult on_face = regressor.fit(img, ft::aligned_reference(model->frame, truth));
  // The same shape moved to the image corner, at a third of the size.
  ft::Similarity off;
  off.a = 0.33f;
  ft::Shape corner = ft::transform(off, ft::aligned_reference(model->frame, truth));
  ft::FitResult off_face = regressor.fit(img, corner);
  EXPECT_GT(on_face.confidence, 0.5f);
  EXPECT_LT(off_face.confidence, 0.5f);
}

TEST(LandmarkTracker, ResidualStdComesFromTheModel) {
  ft::LandmarkTracker tracker = make_tracker();
  for (int i = 0; i < ft::kShapePoints; ++i)
    EXPECT_EQ(tracker.residual_std_iod()[i], shipped_model()->residual_std_iod[i]);
}

// prior_every_stage: each stage's output but the last is pulled by the prior
// before the next stage describes it, in fit() as in this step-by-step
// reference; the final shape is pulled once more, as always.
TEST(LandmarkTracker, APriorBetweenStagesPullsEachStagesOutput) {
  ft::SdmModel every = *shipped_model();
  every.prior_every_stage = true;
  if (every.shape_prior.empty()) GTEST_SKIP() << "the shipped model has no shape prior";
  auto model = std::make_shared<const ft::SdmModel>(every);
  ft::SdmRegressor regressor(model);
  cv::Mat img = face_image();
  std::vector<cv::Rect> boxes = detected_boxes(*model, img);
  ASSERT_FALSE(boxes.empty());
  const ft::Shape start = ft::shape_in_box(model->box_shape, cv::Rect2f(boxes.front()));
  ft::FitResult fit = regressor.fit(img, start);

  ft::PreparedFace face = ft::prepare_face(img, start, model->frame);
  ft::FeatureScratch scratch;
  std::vector<float> descriptors(static_cast<size_t>(ft::kShapePoints) * ft::kDescriptorSize), phi;
  ft::Shape shape = start;
  for (size_t t = 0; t < model->stages.size(); ++t) {
    const ft::SdmStage& stage = model->stages[t];
    phi.assign(static_cast<size_t>(stage.feature_size()), 0.0f);
    ft::StageInput in = ft::describe_shape(face, shape, stage.frame, stage.cell, stage.norm, scratch, descriptors.data());
    ft::project_descriptors(stage, descriptors.data(), phi.data());
    shape = ft::apply_stage(stage, in, phi.data());
    if (t + 1 < model->stages.size()) shape = model->shape_prior.apply(shape);
  }
  for (int i = 0; i < ft::kShapePoints; ++i) ASSERT_EQ(fit.cascade_shape[i], shape[i]) << i;
  const ft::Shape pulled = model->shape_prior.apply(shape);
  for (int i = 0; i < ft::kShapePoints; ++i) ASSERT_EQ(fit.shape[i], pulled[i]) << i;

  // It is a different cascade from the final-shape-only one, and still on the face.
  ft::SdmModel final_only = every;
  final_only.prior_every_stage = false;
  ft::SdmRegressor plain(std::make_shared<const ft::SdmModel>(final_only));
  EXPECT_GT(ft::nme(plain.fit(img, start).cascade_shape, fit.cascade_shape), 0.0f);
  EXPECT_LT(ft::nme(fit.shape, ft::read_pts(kFace + ".pts")), 0.08f);
}

}  // namespace

// Detection mode keeps the first box whose fit the confidence classifier
// accepts: a larger false positive on the background must not become the face.
TEST(LandmarkTracker, DetectionSkipsABoxWhoseFitIsRejected) {
  auto model = shipped_model();
  ft::SdmRegressor regressor(model);
  cv::Mat img = face_image();
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  std::vector<cv::Rect> boxes = detected_boxes(*model, img);
  ASSERT_FALSE(boxes.empty());
  // A flat gray image the size of the face box, pasted on the image's corner,
  // stands in for a false positive; it is listed first, as the largest box.
  cv::Rect real = boxes.front();
  cv::Mat canvas(img.rows + real.height + 20, img.cols + real.width + 20, CV_8UC1, cv::Scalar(128));
  img.copyTo(canvas(cv::Rect(0, 0, img.cols, img.rows)));
  cv::Rect fake(img.cols + 10, img.rows + 10, real.width, real.height);
  std::vector<cv::Rect> candidates = {fake, real};

  ft::DetectionFit gated = ft::fit_first_accepted(regressor, canvas, candidates, 0.5f);
  ASSERT_TRUE(gated.accepted.has_value());
  EXPECT_EQ(gated.tried, 2);
  EXPECT_EQ(gated.accepted_box, 1);
  EXPECT_LT(gated.first->confidence, 0.5f);  // the fake box's fit was looked at and refused
  EXPECT_LT(ft::nme(gated.accepted->shape, truth), 0.08f);

  // With no confidence test the largest box wins, whatever is in it.
  ft::DetectionFit ungated = ft::fit_first_accepted(regressor, canvas, candidates, 0.0f);
  EXPECT_EQ(ungated.accepted_box, 0);
  // And a candidate limit of one never looks past the first box.
  EXPECT_FALSE(ft::fit_first_accepted(regressor, canvas, candidates, 0.5f, 1).accepted.has_value());
}

// The mirrored view works in the flipped face region's pixels and maps back:
// a slip in that mapping (a missing flip, the wrong index map, an offset) moves
// the refined shape far from both the first fit and the annotation. It holds
// for the whole cascade (the default) and for only its last stage started
// from the mirrored first fit (--mirror-stages 1), a different second view;
// stage counts are clamped to 1..T.
TEST(LandmarkTracker, MirrorRefinementStaysOnTheFace) {
  auto model = shipped_model();
  ft::SdmRegressor regressor(model);
  cv::Mat img = face_image();
  ft::Shape truth = ft::read_pts(kFace + ".pts");
  std::vector<cv::Rect> boxes = detected_boxes(*model, img);
  ASSERT_FALSE(boxes.empty());
  ft::FitResult first = regressor.fit(img, ft::shape_in_box(model->box_shape, cv::Rect2f(boxes.front())));
  ft::FitResult whole = regressor.mirror_refine(img, first);
  ft::FitResult last = regressor.mirror_refine(img, first, 1);
  for (const ft::FitResult* refined : {&whole, &last}) {
    ASSERT_TRUE(ft::is_finite(refined->shape));
    EXPECT_LT(ft::nme(refined->shape, truth), 0.08f);
    EXPECT_LT(ft::nme(refined->shape, first.shape), 0.03f);  // two views of one face agree closely
    EXPECT_GT(ft::nme(refined->shape, first.shape), 0.0f);   // but the second view is a real second fit
    EXPECT_LE(refined->confidence, first.confidence);
  }
  EXPECT_GT(ft::nme(last.shape, whole.shape), 0.0f);
  const int stages = static_cast<int>(model->stages.size());
  EXPECT_TRUE(same_fit(regressor.mirror_refine(img, first, stages), whole));
  EXPECT_TRUE(same_fit(regressor.mirror_refine(img, first, stages + 5), whole));
  EXPECT_TRUE(same_fit(regressor.mirror_refine(img, first, 0), last));
  EXPECT_TRUE(same_fit(regressor.mirror_refine(img, first, -3), last));
}

// The model's shape prior is applied exactly once: to the cascade's shape in
// fit(), and to the average of the two views (not to each, nor twice) in
// mirror_refine(). A strong prior makes a second application visible.
TEST(LandmarkTracker, TheShapePriorIsAppliedOnceToTheFinalShape) {
  ft::SdmModel with_prior = *shipped_model();
  // Any prior will do: the annotation, jittered.
  const ft::Shape truth = ft::read_pts(kFace + ".pts");
  std::mt19937 rng(2);
  std::normal_distribution<float> g(0.0f, 2.0f);
  std::vector<ft::Shape> shapes(40, truth);
  for (auto& s : shapes)
    for (auto& p : s) p += cv::Point2f(g(rng), g(rng));
  with_prior.shape_prior = ft::ShapePrior::fit(shapes, 0.05f);
  with_prior.prior_every_stage = false;  // the final shape's prior alone (the shipped model also pulls between stages)
  auto model = std::make_shared<const ft::SdmModel>(with_prior);
  ft::SdmRegressor regressor(model);
  cv::Mat img = face_image();
  std::vector<cv::Rect> boxes = detected_boxes(*model, img);
  ASSERT_FALSE(boxes.empty());
  ft::FitResult first = regressor.fit(img, ft::shape_in_box(model->box_shape, cv::Rect2f(boxes.front())));
  const ft::Shape once = model->shape_prior.apply(first.cascade_shape);
  for (int i = 0; i < ft::kShapePoints; ++i) ASSERT_EQ(first.shape[i], once[i]) << i;
  EXPECT_GT(ft::nme(first.shape, first.cascade_shape), 1e-3f);  // the prior did move it
  ft::FitResult refined = regressor.mirror_refine(img, first);
  const ft::Shape pulled = model->shape_prior.apply(refined.cascade_shape);
  for (int i = 0; i < ft::kShapePoints; ++i) ASSERT_EQ(refined.shape[i], pulled[i]) << i;
  // The average is of the cascades' own shapes: the first fit's, not its pulled one.
  EXPECT_LT(ft::nme(refined.cascade_shape, first.cascade_shape), 0.03f);
  EXPECT_GT(ft::nme(refined.shape, model->shape_prior.apply(refined.shape)), 1e-4f);  // pulling again would move it
}
