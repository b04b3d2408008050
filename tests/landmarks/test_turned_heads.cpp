// Turned heads: the yaw estimated from the points, the visibility table, the
// flipped face region of the mirrored profile view, and the landmark stage
// with the shipped profile model on a real face turned about 61 degrees
// (tests/data/aflw_image02615) and on its mirror image; the CNN search, its
// rolled starts on a tilted face (tests/data/aflw_image01874) and the profile
// contest, and its colour pass on a face turned about 63 degrees that the CNN
// finds on the colour photo only (tests/data/aflw_image01846).
//
// What the tracker tests show and cannot: there is no annotated video of a
// turning head here. One "sequence" is the still profile face repeated, then
// its mirror image (a jump from one side to the other): a profile face is found
// by the detection cycle, tracked by the profile model without drifting, lost
// when the face jumps to the other side and re-detected there in the other view.
// The other is a real face warped by yaw one degree a frame (turned_photo.h):
// the hand-over between the views on a turn, on a face whose hair and ears do
// not turn with it. Neither shows a real head turning.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "landmarks/landmark_tracker.h"
#include "landmarks/pts_io.h"
#include "landmarks/view_fit.h"
#include "landmarks/visibility.h"
#include "landmarks/turned_photo.h"

namespace {

const std::string kFrontal = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";
const std::string kProfile = std::string(FT_TEST_DATA_DIR) + "/aflw_image02615";
const std::string kTilted = std::string(FT_TEST_DATA_DIR) + "/aflw_image01874";
const std::string kColourOnly = std::string(FT_TEST_DATA_DIR) + "/aflw_image01846";

std::shared_ptr<const ft::SdmModel> model_file(const char* name) {
  return std::make_shared<const ft::SdmModel>(ft::load_model(std::string(FT_SOURCE_DIR) + "/models/" + name));
}

// Mean point error over sqrt(w * h) of the annotated points' box (the AFLW2000 protocol).
float box_nme(const ft::Shape& fit, const ft::Shape& truth) {
  const cv::Rect2f b = ft::bounding_box(truth);
  double sum = 0;
  for (int i = 0; i < ft::kShapePoints; ++i) sum += cv::norm(fit[i] - truth[i]);
  return static_cast<float>(sum / ft::kShapePoints / std::sqrt(b.width * b.height));
}

struct Still {
  cv::Mat image;
  ft::Shape truth;
};

Still still(const std::string& face, bool mirrored = false) {
  Still s{cv::imread(face + ".jpg", cv::IMREAD_GRAYSCALE), ft::read_pts(face + ".pts")};
  EXPECT_FALSE(s.image.empty()) << face;
  if (mirrored) {
    cv::flip(s.image, s.image, 1);
    s.truth = ft::mirror_shape(s.truth, s.image.cols);
  }
  return s;
}

TEST(TurnedHeads, EstimatedYawFollowsTheTurnAndItsSide) {
  const float frontal = ft::estimated_yaw_deg(still(kFrontal).truth);
  const float profile = ft::estimated_yaw_deg(still(kProfile).truth);
  EXPECT_LT(std::fabs(frontal), 20.0f);
  EXPECT_GT(profile, 40.0f);  // labels.csv: yaw +61, the nose to the image's left
  EXPECT_NEAR(ft::estimated_yaw_deg(still(kProfile, true).truth), -profile, 1e-3f);
  EXPECT_EQ(ft::view_of_shape(still(kProfile).truth, 40.0f), ft::FaceView::kNoseLeft);
  EXPECT_EQ(ft::view_of_shape(still(kProfile, true).truth, 40.0f), ft::FaceView::kNoseRight);
  EXPECT_EQ(ft::view_of_shape(still(kFrontal).truth, 40.0f), ft::FaceView::kFrontal);
}

TEST(TurnedHeads, VisibilityHidesTheFarSideOnly) {
  for (uint8_t v : ft::visible_landmarks_at_yaw(0.0f)) EXPECT_EQ(v, 1);
  for (uint8_t v : ft::visible_landmarks(still(kFrontal).truth)) EXPECT_EQ(v, 1);
  const auto left = ft::visible_landmarks_at_yaw(70.0f), right = ft::visible_landmarks_at_yaw(-70.0f);
  EXPECT_EQ(left[0], 0);   // the far jaw end (nose to the left: the image's left side turns away)
  EXPECT_EQ(left[36], 0);  // the far eye's outer corner
  EXPECT_EQ(left[16], 1);  // the near jaw end: the silhouette, kept
  EXPECT_EQ(left[45], 1);
  EXPECT_EQ(left[30], 1);  // the nose tip is always seen
  const auto& m = ft::mirror_index();
  for (int i = 0; i < ft::kShapePoints; ++i) EXPECT_EQ(right[static_cast<size_t>(i)], left[static_cast<size_t>(m[i])]) << i;
  int hidden_at_50 = 0;
  for (uint8_t v : ft::visible_landmarks_at_yaw(50.0f)) hidden_at_50 += v == 0;
  EXPECT_EQ(hidden_at_50, 2);  // points 0 and 5 from 45 degrees
}

TEST(TurnedHeads, FlippedRegionMapsShapesBothWays) {
  Still s = still(kProfile);
  ft::FlippedRegion region(s.image, ft::bounding_box(s.truth));
  const ft::Shape in = region.into(s.truth), back = region.back(in);
  for (int i = 0; i < ft::kShapePoints; ++i) {
    EXPECT_NEAR(back[i].x, s.truth[i].x, 1e-3f);
    EXPECT_NEAR(back[i].y, s.truth[i].y, 1e-3f);
  }
  // The same pixel on both sides (the nose tip, rounded to the pixel grid).
  const cv::Point p(cvRound(s.truth[30].x), cvRound(s.truth[30].y));
  const cv::Point q(cvRound(in[ft::mirror_index()[30]].x), cvRound(in[ft::mirror_index()[30]].y));
  EXPECT_EQ(s.image.at<uint8_t>(p), region.image().at<uint8_t>(q));
  // Mirrored, the face's nose points the other way.
  EXPECT_NEAR(ft::estimated_yaw_deg(in), -ft::estimated_yaw_deg(s.truth), 1e-3f);
}

ft::CnnDetectorOptions bundled_cnn() {
  ft::CnnDetectorOptions cnn;
  cnn.model_path = std::string(FT_SOURCE_DIR) + "/models/" + ft::kDefaultCnnDetectorModel;
  return cnn;
}

// The bundled models with the turned-head search the profile model was fitted
// to, as make_landmark_tracker builds them: the CNN detector's or the profile cascade's.
ft::LandmarkTracker profile_tracker() {
  auto frontal = model_file(ft::kDefaultLandmarkModel);
  auto profile = model_file(ft::kDefaultProfileModel);
  ft::DetectorOptions o = ft::detector_options_for(*frontal, nullptr, 60);
  if (ft::is_cnn_detector_name(profile->detector_cascade)) {
    const ft::CnnDetectorOptions cnn = bundled_cnn();
    return ft::LandmarkTracker(frontal, o, 0.5f, 1, profile, &cnn);
  }
  o.profile_cascade_path = ft::cascade_path_for(profile->detector_cascade);
  return ft::LandmarkTracker(frontal, o, 0.5f, 1, profile);
}

// Frames until the tracker finds the face (at most `limit`), -1 if it never does.
int frames_to_find(ft::LandmarkTracker& t, const cv::Mat& image, int limit, ft::LandmarkResult& r) {
  for (int k = 1; k <= limit; ++k) {
    r = t.process(image);
    if (r.found) return k;
  }
  return -1;
}

TEST(TurnedHeads, ProfileFaceIsFoundTrackedAndFoundAgainOnTheOtherSide) {
  ft::LandmarkTracker t = profile_tracker();
  for (bool mirrored : {false, true}) {
    SCOPED_TRACE(mirrored ? "mirrored" : "as it is");
    Still s = still(kProfile, mirrored);
    ft::LandmarkResult r;
    const int k = frames_to_find(t, s.image, 6, r);  // the cycle: upright, profile, ...
    ASSERT_GT(k, 0);
    EXPECT_EQ(r.view, mirrored ? ft::FaceView::kNoseRight : ft::FaceView::kNoseLeft);
    EXPECT_LT(box_nme(r.points, s.truth), 0.08f);
    int hidden = 0;
    for (uint8_t v : r.visible) hidden += v == 0;
    EXPECT_GT(hidden, 0);  // about 60 degrees: the far jaw end at least
    EXPECT_EQ(r.visible[mirrored ? 0 : 16], 1);  // the near jaw end is seen
    // Tracked on: no detector, the same view, no drift.
    ft::LandmarkResult next = t.process(s.image);
    for (int i = 0; i < 5; ++i) next = t.process(s.image);
    ASSERT_TRUE(next.found);
    EXPECT_FALSE(next.detected);
    EXPECT_EQ(next.view, r.view);
    EXPECT_LT(box_nme(next.points, s.truth), 0.08f);
  }
}

// The CNN search (detect_cnn_and_fit) with the bundled models.
struct BundledCnnSearch {
  ft::SdmRegressor frontal{model_file(ft::kDefaultLandmarkModel)};
  ft::SdmRegressor profile{model_file(ft::kDefaultProfileModel)};
  ft::CnnFaceDetector cnn{bundled_cnn()};
  ft::DetectionSearch run(const cv::Mat& image, const ft::BoxFitMode& mode = {}) {
    return ft::detect_cnn_and_fit(cnn, ft::ViewRegressors{&frontal, &profile}, image, 0.5f, mode);
  }
};

// The CNN search: a CNN box is fitted by the frontal model first, and
// a face the frontal model accepts stays frontal.
TEST(TurnedHeads, CnnSearchFitsAFrontalFaceInTheFrontalView) {
  BundledCnnSearch search;
  const Still s = still(kFrontal);
  ft::DetectionSearch found = search.run(s.image);
  ASSERT_TRUE(found.fit.accepted.has_value());
  EXPECT_EQ(found.fit.view, ft::FaceView::kFrontal);
  EXPECT_LT(box_nme(found.fit.accepted->shape, s.truth), 0.05f);
  cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(search.run(flat).fit.accepted);
}

// With the CNN, the tracker's turned-head entries of the search cycle run it:
// a face the cascade cannot see (its smallest face set larger than the image)
// is found within the cycle and then tracked.
TEST(TurnedHeads, TrackerWithTheCnnFindsAFaceTheCascadesMiss) {
  auto frontal = model_file(ft::kDefaultLandmarkModel);
  auto profile = model_file(ft::kDefaultProfileModel);
  const ft::CnnDetectorOptions cnn = bundled_cnn();
  const Still s = still(kFrontal);
  const int blind = 2 * std::max(s.image.cols, s.image.rows);
  ft::LandmarkTracker without(frontal, ft::detector_options_for(*frontal, nullptr, blind), 0.5f, 1, profile);
  ft::LandmarkResult r;
  EXPECT_EQ(frames_to_find(without, s.image, 6, r), -1);
  ft::LandmarkTracker with(frontal, ft::detector_options_for(*frontal, nullptr, blind), 0.5f, 1, profile, &cnn);
  ASSERT_GT(frames_to_find(with, s.image, 6, r), 0);
  EXPECT_LT(box_nme(r.points, s.truth), 0.05f);
  r = with.process(s.image);
  EXPECT_TRUE(r.found);
  EXPECT_FALSE(r.detected);
}

// The profile contest: a frontal fit of the turned face (the frontal model
// from the annotation's box) is replaced by the profile model's fit in the
// face's view, which lands closer; a frontal face's frontal fit stays frontal.
TEST(TurnedHeads, TheProfileContestTakesATurnedFaceFromTheFrontalModel) {
  auto frontal = model_file(ft::kDefaultLandmarkModel);
  auto profile = model_file(ft::kDefaultProfileModel);
  ft::SdmRegressor f(frontal), p(profile);
  const ft::ViewRegressors regs{&f, &p};
  ft::BoxFitMode contest;
  ASSERT_TRUE(contest.profile_contest_margin.has_value());  // on by default
  for (bool turned : {true, false}) {
    SCOPED_TRACE(turned ? "turned" : "frontal");
    const Still s = still(turned ? kProfile : kFrontal);
    const ft::FitResult first = ft::refit_from_shape(regs, ft::FaceView::kFrontal, s.image, s.truth);
    const ft::ViewedFit out = ft::contest_frontal_fit(regs, s.image, {first, ft::FaceView::kFrontal}, 0.0f, contest);
    if (turned) {
      EXPECT_EQ(out.view, ft::FaceView::kNoseLeft);
      EXPECT_LT(box_nme(out.fit.shape, s.truth), box_nme(first.shape, s.truth));
    } else {
      EXPECT_EQ(out.view, ft::FaceView::kFrontal);
    }
    ft::BoxFitMode off;
    off.profile_contest_margin.reset();
    EXPECT_EQ(ft::contest_frontal_fit(regs, s.image, {first, ft::FaceView::kFrontal}, 0.0f, off).view,
              ft::FaceView::kFrontal);
  }
}

TEST(TurnedHeads, WithoutAProfileModelTheProfileFaceIsNotFound) {
  auto frontal = model_file(ft::kDefaultLandmarkModel);
  ft::LandmarkTracker t(frontal, ft::detector_options_for(*frontal, nullptr, 60), 0.5f);
  ft::LandmarkResult r;
  EXPECT_EQ(frames_to_find(t, still(kProfile).image, 6, r), -1);  // what the profile search adds
  EXPECT_EQ(r.view, ft::FaceView::kFrontal);
}

// A photo with two people: the turned face of tests/data/aflw_image02615 at the
// right, full size, and the frontal face of lfpw_image_0001 at 0.4 of its size in
// the top left corner, where the upright search finds it first.
Still two_people() {
  const Still turned = still(kProfile), frontal = still(kFrontal);
  Still s{cv::Mat(turned.image.rows, turned.image.cols + 190, CV_8UC1, cv::Scalar(128)), turned.truth};
  turned.image.copyTo(s.image(cv::Rect(190, 0, turned.image.cols, turned.image.rows)));
  cv::Mat small;
  cv::resize(frontal.image, small, cv::Size(), 0.4, 0.4, cv::INTER_AREA);
  small.copyTo(s.image(cv::Rect(5, 5, small.cols, small.rows)));
  for (cv::Point2f& q : s.truth) q.x += 190.0f;
  return s;
}

// With set_look_for_nearer_face, the tracker follows the nearer face: the upright search takes
// the small frontal face, and on the next frame the CNN search finds the large
// turned one, which is then the face (a new face: the kernel starts over); the
// frame after that is tracked as usual.
TEST(TurnedHeads, TheTrackerTakesTheNearerTurnedFaceOnTheFrameAfterAnUprightFind) {
  ft::LandmarkTracker t = profile_tracker();
  t.set_look_for_nearer_face(true);
  const Still s = two_people();
  ft::LandmarkResult r = t.process(s.image);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.new_face);
  EXPECT_FALSE(r.other_face);
  EXPECT_EQ(r.view, ft::FaceView::kFrontal);
  EXPECT_LT(r.box.x + r.box.width, 190.0f);  // the small face in the corner
  r = t.process(s.image);
  ASSERT_TRUE(r.found);
  EXPECT_TRUE(r.detected);
  EXPECT_TRUE(r.new_face);
  EXPECT_TRUE(r.other_face);
  EXPECT_EQ(r.view, ft::FaceView::kNoseLeft);
  EXPECT_LT(box_nme(r.points, s.truth), 0.08f);
  r = t.process(s.image);
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.detected);
  EXPECT_FALSE(r.new_face);
  EXPECT_FALSE(r.other_face);
  EXPECT_LT(box_nme(r.points, s.truth), 0.08f);
}

// A face alone stays the face through the one CNN search after its upright find,
// and the frame after that runs no detector.
TEST(TurnedHeads, AFaceAloneStaysTheFaceAfterTheOneNearerFaceSearch) {
  ft::LandmarkTracker t = profile_tracker();
  t.set_look_for_nearer_face(true);
  const Still s = still(kFrontal);
  ft::LandmarkResult r = t.process(s.image);
  ASSERT_TRUE(r.found);
  r = t.process(s.image);  // the one CNN search after the upright find: the same face
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.new_face);
  EXPECT_LT(box_nme(r.points, s.truth), 0.05f);
  r = t.process(s.image);
  EXPECT_FALSE(r.detected);
}

}  // namespace

// By default (the option off) the upright find is the face, and the next frame runs no detector.
TEST(TurnedHeads, WithoutTheOptionTheUprightFindStaysTheFace) {
  ft::LandmarkTracker t = profile_tracker();
  const Still s = two_people();
  ft::LandmarkResult r = t.process(s.image);
  ASSERT_TRUE(r.found);
  r = t.process(s.image);
  ASSERT_TRUE(r.found);
  EXPECT_FALSE(r.detected);
  EXPECT_FALSE(r.new_face);
  EXPECT_LT(r.box.x + r.box.width, 190.0f);
}

// is_nearer_other_face: at least twice the area and apart, else not.
TEST(TurnedHeads, ANearerOtherFaceIsTwiceTheAreaAndApart) {
  ft::Shape face;
  for (int i = 0; i < ft::kShapePoints; ++i) {
    const float a = 0.1f * static_cast<float>(i);
    face[i] = cv::Point2f(100.0f + 40.0f * std::cos(a), 100.0f + 50.0f * std::sin(a));
  }
  const auto scaled_at = [&](float k, cv::Point2f to) {
    ft::Shape s;
    for (int i = 0; i < ft::kShapePoints; ++i) s[i] = to + k * (face[i] - cv::Point2f(100.0f, 100.0f));
    return s;
  };
  EXPECT_TRUE(ft::is_nearer_other_face(scaled_at(1.5f, {400.0f, 300.0f}), face));   // area x 2.25, apart
  EXPECT_FALSE(ft::is_nearer_other_face(scaled_at(1.3f, {400.0f, 300.0f}), face));  // area x 1.69
  EXPECT_FALSE(ft::is_nearer_other_face(face, scaled_at(1.5f, {400.0f, 300.0f})));   // the smaller one
  EXPECT_FALSE(ft::is_nearer_other_face(scaled_at(3.0f, {110.0f, 105.0f}), face));   // the same face, larger
}

// rolled_in_box turns a shape about the box's centre: distances to the centre
// are kept and a point right of the centre moves by the roll's angle.
TEST(TurnedHeads, RolledInBoxTurnsAboutTheBoxCentre) {
  const cv::Rect2f box(10, 20, 100, 100);
  ft::Shape s{};
  for (int i = 0; i < ft::kShapePoints; ++i) s[i] = {60.0f + static_cast<float>(i), 70.0f};
  const float roll = 0.5f;
  const ft::Shape r = ft::rolled_in_box(s, box, roll);
  const cv::Point2f centre(60, 70);
  for (int i = 1; i < ft::kShapePoints; ++i) {
    EXPECT_NEAR(cv::norm(r[i] - centre), cv::norm(s[i] - centre), 1e-3);
    EXPECT_NEAR(std::atan2(r[i].y - centre.y, r[i].x - centre.x), roll, 1e-4);
  }
  EXPECT_EQ(ft::rolled_in_box(s, box, 0.0f), s);
}

// A real face tilted by about 36 degrees (tests/data/aflw_image01874: yaw -8,
// roll +36 by its labels): the CNN finds its box, but no upright start lands;
// the rolled starts (BoxFitMode::cnn_roll_rad, on by default) fit it, in the
// frontal view.
TEST(TurnedHeads, TheCnnBoxOfATiltedFaceIsFittedFromARolledStart) {
  BundledCnnSearch search;
  const Still s = still(kTilted);
  ft::BoxFitMode upright;
  upright.cnn_roll_rad = 0.0f;
  const ft::DetectionSearch without = search.run(s.image, upright);
  ASSERT_FALSE(without.boxes.empty());
  EXPECT_FALSE(without.fit.accepted.has_value());
  const ft::DetectionSearch with = search.run(s.image);
  ASSERT_TRUE(with.fit.accepted.has_value());
  EXPECT_EQ(with.fit.view, ft::FaceView::kFrontal);
  EXPECT_LT(box_nme(with.fit.accepted->shape, s.truth), 0.05f);
}

// The bars a CNN box's fits must clear, by view (BoxFitMode::cnn_frontal_confidence,
// cnn_profile_confidence): at the found fit's own confidence the same fit is
// accepted in the same view; at 1 (no fit's confidence reaches it) no fit of
// that view is, while the other view's bar stays min_confidence.
TEST(TurnedHeads, ACnnBoxFitMustClearItsViewsBar) {
  BundledCnnSearch search;
  for (const std::string& name : {kFrontal, kProfile}) {
    SCOPED_TRACE(name);
    const ft::DetectionSearch found = search.run(still(name).image);
    ASSERT_TRUE(found.fit.accepted.has_value());
    const bool frontal = found.fit.view == ft::FaceView::kFrontal;
    EXPECT_EQ(frontal, name == kFrontal);
    auto with_bar = [&](float bar) {
      ft::BoxFitMode mode;
      (frontal ? mode.cnn_frontal_confidence : mode.cnn_profile_confidence) = bar;
      return search.run(still(name).image, mode);
    };
    const ft::DetectionSearch at = with_bar(found.fit.accepted->confidence);
    ASSERT_TRUE(at.fit.accepted.has_value());
    EXPECT_EQ(at.fit.view, found.fit.view);
    EXPECT_EQ(at.fit.accepted->shape, found.fit.accepted->shape);
    const ft::DetectionSearch above = with_bar(1.0f);
    if (above.fit.accepted) {
      EXPECT_NE(above.fit.view == ft::FaceView::kFrontal, frontal);
    }
  }
}

// A real face turned 70 degrees in the image plane (the frontal test face, picture
// and points turned together): the CNN's upright boxes give no accepted fit, and the
// CNN on the frame turned back by 60 degrees (BoxFitMode::cnn_frame_roll_rad) finds
// it; the fit lands on the turned points, and the accepted box carries the roll.
TEST(TurnedHeads, AHeadOnItsSideIsFoundOnTheTurnedFrame) {
  BundledCnnSearch search;
  const Still upright = still(kFrontal);
  const cv::Point2f centre(0.5f * static_cast<float>(upright.image.cols - 1),
                           0.5f * static_cast<float>(upright.image.rows - 1));
  const cv::Mat turn = cv::getRotationMatrix2D(centre, -70.0, 1.0);  // clockwise on screen
  Still s;
  cv::warpAffine(upright.image, s.image, turn, upright.image.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  std::vector<cv::Point2f> points(upright.truth.begin(), upright.truth.end()), turned_points;
  cv::transform(points, turned_points, turn);
  std::copy(turned_points.begin(), turned_points.end(), s.truth.begin());
  const ft::ViewRegressors views{&search.frontal, &search.profile};
  EXPECT_FALSE(search.run(s.image).fit.accepted.has_value());
  ft::BoxFitMode off;
  off.cnn_frame_roll_rad = 0.0f;
  EXPECT_FALSE(ft::detect_cnn_turned_frame_and_fit(search.cnn, views, s.image, 0.5f, off).fit.accepted);
  const ft::BoxFitMode on;  // the default: 60 degrees each way
  EXPECT_NEAR(on.cnn_frame_roll_rad, 60.0 * M_PI / 180.0, 1e-6);
  const ft::DetectionSearch found = ft::detect_cnn_turned_frame_and_fit(search.cnn, views, s.image, 0.5f, on);
  ASSERT_TRUE(found.fit.accepted.has_value());
  EXPECT_LT(box_nme(found.fit.accepted->shape, s.truth), 0.05f);
  ASSERT_GE(found.fit.accepted_box, 0);
  EXPECT_NEAR(found.boxes[static_cast<size_t>(found.fit.accepted_box)].roll_rad, on.cnn_frame_roll_rad, 1e-6);
  // The tracker runs one side per frame of its search cycle: found within the
  // cycle, on the fit the search gives, and tracked from the next frame.
  ft::LandmarkTracker t = profile_tracker();
  ft::LandmarkResult r;
  const int k = frames_to_find(t, s.image, t.search_cycle_frames(), r);
  ASSERT_GT(k, 0) << "not found within the search cycle of " << t.search_cycle_frames() << " frames";
  EXPECT_LT(box_nme(r.points, s.truth), 0.05f);
  r = t.process(s.image);
  EXPECT_TRUE(r.found && !r.detected);
}

// The colour pass (detect_cnn_gray_then_colour): on the gray photo none of the
// CNN's boxes of this turned face gives an accepted fit; without colour the
// search stays empty, with the colour photo the face is fitted in a profile view.
TEST(TurnedHeads, TheColourPassFindsATurnedFaceTheGrayCnnMisses) {
  BundledCnnSearch search;
  const Still s = still(kColourOnly);
  const cv::Mat bgr = cv::imread(kColourOnly + ".jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  const ft::ViewRegressors views{&search.frontal, &search.profile};
  EXPECT_FALSE(search.run(s.image).fit.accepted.has_value());
  const auto no_colour = [] { return cv::Mat(); };
  EXPECT_FALSE(ft::detect_cnn_gray_then_colour(search.cnn, views, s.image, no_colour, 0.5f, {}).fit.accepted);
  const auto colour = [&bgr] { return bgr; };
  const ft::DetectionSearch found = ft::detect_cnn_gray_then_colour(search.cnn, views, s.image, colour, 0.5f, {});
  ASSERT_TRUE(found.fit.accepted.has_value());
  EXPECT_NE(found.fit.view, ft::FaceView::kFrontal);
  EXPECT_LT(box_nme(found.fit.accepted->shape, s.truth), 0.05f);
}

// The tracker asks for colour only on the colour entry of its search cycle (the
// second CNN entry): given the colour photo it finds the face within the cycle,
// given nothing it does not; once tracking, it never asks.
TEST(TurnedHeads, TrackerFindsTheColourOnlyFaceWhenGivenColour) {
  auto frontal = model_file(ft::kDefaultLandmarkModel);
  auto profile = model_file(ft::kDefaultProfileModel);
  const ft::CnnDetectorOptions cnn = bundled_cnn();
  const Still s = still(kColourOnly);
  const cv::Mat bgr = cv::imread(kColourOnly + ".jpg", cv::IMREAD_COLOR);
  int asked = 0;
  const auto colour = [&bgr, &asked] {
    ++asked;
    return bgr;
  };
  ft::LandmarkTracker gray_only(frontal, ft::detector_options_for(*frontal, nullptr, 60), 0.5f, 1, profile, &cnn);
  ft::LandmarkTracker with_colour(frontal, ft::detector_options_for(*frontal, nullptr, 60), 0.5f, 1, profile, &cnn);
  ft::LandmarkResult r;
  EXPECT_EQ(frames_to_find(gray_only, s.image, 12, r), -1);
  int k = 0;
  for (k = 1; k <= 12 && !r.found; ++k) r = with_colour.process(s.image, nullptr, colour);
  ASSERT_TRUE(r.found);
  EXPECT_LT(box_nme(r.points, s.truth), 0.05f);
  EXPECT_GE(asked, 1);
  EXPECT_LT(asked, k);  // only the colour entries of the cycle ask
  const int asked_when_found = asked;
  r = with_colour.process(s.image, nullptr, colour);
  EXPECT_TRUE(r.found);
  EXPECT_FALSE(r.detected);
  EXPECT_EQ(asked, asked_when_found);  // tracking never asks
}

namespace {

// The 68 3D points of NAME in an AFLW2000-3D labels.csv; false if it is absent or malformed.
bool read_label_points(const std::string& labels_csv, const std::string& name, ft::Points3d& out) {
  std::ifstream in(labels_csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, name.size() + 1, name + ",") != 0) continue;
    std::stringstream cells(line);
    std::string cell;
    std::vector<float> v;
    std::getline(cells, cell, ',');  // the name
    while (std::getline(cells, cell, ',')) v.push_back(std::stof(cell));
    if (v.size() != 3 + 3 * out.size()) return false;
    for (size_t i = 0; i < out.size(); ++i) out[i] = {v[3 + 3 * i], v[4 + 3 * i], v[5 + 3 * i]};
    return true;
  }
  return false;
}

// The face the warped turns start from: tests/data/aflw2000/image00026, at 25 degrees of yaw.
bool load_turning_face(cv::Mat& photo, ft::Points3d& points) {
  const std::string dir = std::string(FT_TEST_DATA_DIR) + "/aflw2000";
  photo = cv::imread(dir + "/image00026.jpg", cv::IMREAD_GRAYSCALE);
  return !photo.empty() && read_label_points(dir + "/labels.csv", "image00026", points);
}

// The fitted points' image positions, as the hand points `turn-stills` carries.
std::vector<cv::Point2f> image_points(const ft::Points3d& p3) {
  std::vector<cv::Point2f> points;
  for (const cv::Point3f& q : p3) points.emplace_back(q.x, q.y);
  return points;
}

}  // namespace

// Points carried through the warp (turned_photo's `carried`, what `turn-stills` moves a
// hand annotation with): the fitted points themselves land on their turned projections, a
// turn of 0 moves nothing, and a point off the face moves less than the face does.
TEST(TurnedHeads, CarriedPointsMoveWithThePixelsUnderThem) {
  cv::Mat photo;
  ft::Points3d p3;
  ASSERT_TRUE(load_turning_face(photo, p3));
  std::vector<cv::Point2f> carried = image_points(p3);
  const cv::Point2f corner(3.0f, 3.0f);
  carried.push_back(corner);
  const ft::TurnedPhoto still = ft::turned_photo(photo, p3, 0.0f, carried);
  ASSERT_EQ(still.carried.size(), carried.size());
  for (size_t i = 0; i < carried.size(); ++i) EXPECT_LT(cv::norm(still.carried[i] - carried[i]), 1e-3) << i;
  const ft::TurnedPhoto t = ft::turned_photo(photo, p3, 20.0f, carried);
  ASSERT_EQ(t.carried.size(), carried.size());
  float face_moved = 0;
  for (size_t i = 0; i < p3.size(); ++i) {
    EXPECT_LT(cv::norm(t.carried[i] - t.points[i]), 1e-2) << i;
    face_moved = std::max(face_moved, static_cast<float>(cv::norm(t.points[i] - carried[i])));
  }
  EXPECT_GT(face_moved, 5.0f) << "a turn of 20 degrees moves the face";
  EXPECT_LT(cv::norm(t.carried.back() - corner), 1.0) << "the frame's corner stays behind the face";
}

// A nod (nodded_photo, what `turn-stills --nod` writes): 0 moves nothing; lifting the face
// brings the nose tip (30) nearer the eyes' line in the image and lowering it takes the tip
// farther, while the nodded points keep their x (the axis is horizontal) and the carried hand
// points follow the pixels as in a turn.
TEST(TurnedHeads, NoddedFaceMovesTheNoseAlongTheImageVertical) {
  cv::Mat photo;
  ft::Points3d p3;
  ASSERT_TRUE(load_turning_face(photo, p3));
  const std::vector<cv::Point2f> carried = image_points(p3);
  const ft::TurnedPhoto still = ft::nodded_photo(photo, p3, 0.0f, carried);
  for (size_t i = 0; i < carried.size(); ++i) EXPECT_LT(cv::norm(still.carried[i] - carried[i]), 1e-3) << i;
  EXPECT_EQ(cv::norm(still.image, photo, cv::NORM_INF), 0.0) << "a nod of 0 leaves the photo as it is";
  auto nose_below_eyes = [](const ft::Shape& s) { return s[30].y - 0.5f * (s[36].y + s[45].y); };
  const float level = nose_below_eyes(still.points);
  const ft::TurnedPhoto up = ft::nodded_photo(photo, p3, 15.0f, carried);
  const ft::TurnedPhoto down = ft::nodded_photo(photo, p3, -15.0f, carried);
  EXPECT_LT(nose_below_eyes(up.points), level - 2.0f) << "lifted: the nose tip rises toward the eyes";
  EXPECT_GT(nose_below_eyes(down.points), level + 2.0f) << "lowered: the nose tip drops";
  for (size_t i = 0; i < p3.size(); ++i) {
    EXPECT_NEAR(up.points[i].x, p3[i].x, 1e-3) << i;
    EXPECT_LT(cv::norm(up.carried[i] - up.points[i]), 1e-2) << i;
  }
  EXPECT_GT(cv::norm(up.image, photo, cv::NORM_L1), 0.0) << "the nodded photo differs";
}

// A turning head, from stills warped by yaw (turned_photo.h): a real face at 25 degrees of
// yaw (tests/data/aflw2000/image00026) turned on by 35 (to about 60), held, turned back 55 (to
// about 5) and part of the way out again, one degree per frame. Once found, the tracker keeps it
// on every frame without a new detection, the fit stays on the turned points, its estimated yaw
// follows the turn without a jump, and the view hands over: profile at the far end, frontal near
// frontal. The warp turns the face but not the hair and ears, and stretches the far cheek it
// uncovers, so it shows the hand-over's logic on a real texture, not a real turning head.
TEST(TurnedHeads, AWarpedTurnIsTrackedAcrossTheHandOver) {
  cv::Mat photo;
  ft::Points3d p3;
  ASSERT_TRUE(load_turning_face(photo, p3));
  const std::vector<float> turns = ft::turn_schedule(35, 20);
  ft::LandmarkTracker t = profile_tracker();
  std::vector<float> applied, estimated;
  int handovers = 0;
  std::optional<ft::FaceView> last_view;
  for (size_t k = 0; k < turns.size(); ++k) {
    const float d = turns[k];
    SCOPED_TRACE("frame " + std::to_string(k) + ", turned by " + std::to_string(d));
    const ft::TurnedPhoto f = ft::turned_photo(photo, p3, d);
    const ft::LandmarkResult r = t.process(f.image);
    if (!last_view && !r.found) {
      ASSERT_LT(k, 6u) << "not found within the detection cycle";
      continue;
    }
    ASSERT_TRUE(r.found) << "lost";
    if (last_view) {
      EXPECT_FALSE(r.detected) << "found again instead of tracked";
    }
    EXPECT_LT(ft::inner_points_nme(r.points, f.points), 0.06f);
    if (d >= 25.0f) {
      EXPECT_NE(r.view, ft::FaceView::kFrontal) << "about 50 degrees and more: the profile model";
    }
    if (d <= -10.0f) {
      EXPECT_EQ(r.view, ft::FaceView::kFrontal) << "about 15 degrees and less: the frontal model";
    }
    if (last_view && r.view != *last_view) ++handovers;
    last_view = r.view;
    applied.push_back(d);
    estimated.push_back(ft::estimated_yaw_deg(r.points));
    if (estimated.size() >= 2) {
      EXPECT_LT(std::abs(estimated.back() - estimated[estimated.size() - 2]), 10.0f) << "a jump (1 degree a frame)";
    }
  }
  EXPECT_GE(handovers, 1);
  ASSERT_GT(applied.size(), 100u);
  cv::Mat a(applied, false), e(estimated, false), mean_a, sd_a, mean_e, sd_e;
  cv::meanStdDev(a, mean_a, sd_a);
  cv::meanStdDev(e, mean_e, sd_e);
  const double corr = cv::mean((a - mean_a.at<double>(0)).mul(e - mean_e.at<double>(0)))[0] /
                      (sd_a.at<double>(0) * sd_e.at<double>(0));
  EXPECT_GT(std::abs(corr), 0.95) << "the estimated yaw does not follow the turn";
}

// The views of a tracked face on the frames where tracking kept it (no new
// detection), as the test turn goes out and back under `rule`: each frame's
// (previous view, view), and how many frames were tracked.
struct TrackedViews {
  std::vector<std::pair<ft::FaceView, ft::FaceView>> changes;
  int tracked = 0;
};
TrackedViews tracked_views_on_the_turn(const ft::ViewSwitch& rule) {
  TrackedViews out;
  cv::Mat photo;
  ft::Points3d p3;
  EXPECT_TRUE(load_turning_face(photo, p3));
  if (photo.empty()) return out;
  ft::LandmarkTracker t = profile_tracker();
  t.set_view_switch(rule);
  std::optional<ft::FaceView> last_view;
  for (const float d : ft::turn_schedule(35, 20)) {
    const ft::LandmarkResult r = t.process(ft::turned_photo(photo, p3, d).image);
    if (!r.found) {
      last_view.reset();
      continue;
    }
    if (last_view && !r.detected) {
      ++out.tracked;
      if (r.view != *last_view) out.changes.emplace_back(*last_view, r.view);
    }
    last_view = r.view;
  }
  return out;
}

// The hand-over's agreement (ViewSwitch::tracked_max_disagreement): with a bound no two
// models' fits meet, tracking mode never changes the view; only a new detection may. With
// it off (the test above) the same turn hands over while tracked.
TEST(TurnedHeads, TrackingModeHandsOverOnlyWhereTheViewsAgree) {
  ft::ViewSwitch rule;
  rule.tracked_max_disagreement = 1e-5f;
  const TrackedViews v = tracked_views_on_the_turn(rule);
  EXPECT_TRUE(v.changes.empty()) << "a tracked face changed its view " << v.changes.size() << " times";
  EXPECT_GT(v.tracked, 50);
}

// agree_turning_back = false (turned_heads.txt, thirty-sixth round): a bound no
// two fits meet still keeps a tracked face from turning away into a profile
// view, but no longer from being handed back to the frontal one.
TEST(TurnedHeads, WithoutTheAgreementTurningBackATrackedFaceIsHandedBackToFrontal) {
  ft::ViewSwitch rule;
  rule.tracked_max_disagreement = 1e-5f;
  rule.agree_turning_back = false;
  const TrackedViews v = tracked_views_on_the_turn(rule);
  for (const auto& [from, to] : v.changes) EXPECT_EQ(to, ft::FaceView::kFrontal) << "a tracked face turned into a profile view";
  EXPECT_GE(v.changes.size(), 1u) << "with the agreement asked both ways (the test above) no hand-back happens";
}

// hand_back_contest_below_deg (turned_heads.txt, thirty-seventh round, off by
// default): a tracked profile face near frontal is handed back where the
// frontal model's fit is the more confident, the views' agreement not asked.
TEST(TurnedHeads, AHandBackContestHandsBackWhereTheFrontalFitIsMoreConfident) {
  ft::ViewSwitch rule;
  rule.tracked_max_disagreement = 1e-5f;
  rule.hand_back_contest_below_deg = 90.0f;
  const TrackedViews v = tracked_views_on_the_turn(rule);
  for (const auto& [from, to] : v.changes) EXPECT_EQ(to, ft::FaceView::kFrontal) << "a tracked face turned into a profile view";
  EXPECT_GE(v.changes.size(), 1u) << "without the contest (TrackingModeHandsOverOnlyWhereTheViewsAgree) no hand-back happens";
}

// near_profile_below_deg (turned_heads.txt, forty-second round; off by default): tracking mode
// fits a profile view with the near-profile model where the last fit's estimated |yaw| is below
// the bound and with the profile model beyond it; without a near-profile model the bound does
// nothing. The frontal model stands in for a near-profile model here, so that the two fits differ.
TEST(TurnedHeads, TheNearProfileModelTracksAProfileViewBelowItsBound) {
  auto frontal = model_file(ft::kDefaultLandmarkModel);
  auto profile = model_file(ft::kDefaultProfileModel);
  ft::SdmRegressor f(frontal), p(profile), near(frontal);
  const Still s = still(kProfile);
  const float yaw = std::fabs(ft::estimated_yaw_deg(s.truth));
  ASSERT_GT(yaw, 30.0f);
  ft::FitResult last;
  last.shape = s.truth;
  const ft::ViewedFit previous{last, ft::FaceView::kNoseLeft};
  ft::ViewSwitch rule;
  rule.tracked_max_disagreement = 1e-5f;  // no change of view: the fit is the tracking fit itself
  const ft::TrackMode mode{false, false, 0};
  const ft::FitResult by_near = ft::track_in_view(ft::ViewRegressors{&f, &near}, previous.view, s.image, s.truth);
  const ft::FitResult by_profile = ft::track_in_view(ft::ViewRegressors{&f, &p}, previous.view, s.image, s.truth);
  ASSERT_GT(ft::inner_points_nme(by_near.shape, by_profile.shape), 1e-3f);
  for (const float bound : {yaw + 5.0f, yaw - 5.0f}) {
    SCOPED_TRACE("bound " + std::to_string(bound) + ", yaw " + std::to_string(yaw));
    rule.near_profile_below_deg = bound;
    const auto out = ft::track_and_hand_over(ft::ViewRegressors{&f, &p, &near}, s.image, previous, 0.0f, mode, rule);
    ASSERT_TRUE(out.has_value());
    EXPECT_EQ(out->view, ft::FaceView::kNoseLeft);
    EXPECT_EQ(out->fit.shape, bound > yaw ? by_near.shape : by_profile.shape);
    const auto without = ft::track_and_hand_over(ft::ViewRegressors{&f, &p}, s.image, previous, 0.0f, mode, rule);
    ASSERT_TRUE(without.has_value());
    EXPECT_EQ(without->fit.shape, by_profile.shape);
  }
}

// tracked_profile_from_deg (turned_heads.txt, forty-sixth round; off by default): tracking mode
// changes the view at its own angles. With the agreement off the test turn changes view while
// tracked; with tracking's angles set where no fit reaches (from 89 degrees, back below 0) it
// never does, and only a new detection may.
TEST(TurnedHeads, TrackingModeChangesTheViewAtItsOwnAngles) {
  ft::ViewSwitch rule;
  rule.tracked_max_disagreement = 0.0f;
  EXPECT_GE(tracked_views_on_the_turn(rule).changes.size(), 1u);
  rule.tracked_profile_from_deg = 89.0f;
  rule.tracked_frontal_below_deg = 0.0f;
  const TrackedViews v = tracked_views_on_the_turn(rule);
  EXPECT_TRUE(v.changes.empty()) << "a tracked face changed its view " << v.changes.size() << " times";
  EXPECT_GT(v.tracked, 50);
}

namespace {

// A shape whose deviation from the shipped model's prior mean lies along one prior mode
// (`size` times the unit mode; the mean's inter-ocular distance is about 1), placed in the
// image by a turn, a scale of 100 and a shift.
ft::Shape along_mode(const ft::SdmModel& model, int mode, float size) {
  ft::Shape s;
  ft::as_vector(s) = model.shape_prior.mean() + size * model.shape_prior.modes().row(mode).transpose();
  ft::Similarity place;
  place.a = 100.0f * std::cos(0.2f);
  place.b = 100.0f * std::sin(0.2f);
  place.tx = 320.0f;
  place.ty = 240.0f;
  return ft::transform(place, s);
}

float largest_move(const ft::Shape& a, const ft::Shape& b) {
  float m = 0.0f;
  for (int i = 0; i < ft::kShapePoints; ++i) m = std::max(m, static_cast<float>(cv::norm(a[static_cast<size_t>(i)] - b[static_cast<size_t>(i)])));
  return m;
}

}  // namespace

// The tracking start with start_modes K keeps a previous shape's deviation along the
// prior's K largest modes and none along the others; K = 0 is the aligned reference.
TEST(TurnedHeads, TheTrackingStartKeepsOnlyTheLargestModes) {
  const auto model = model_file("landmarks68.ftlm");
  ASSERT_FALSE(model->shape_prior.empty());
  const ft::Shape first_mode = along_mode(*model, 0, 0.3f), sixth_mode = along_mode(*model, 5, 0.3f);
  for (const ft::Shape& previous : {first_mode, sixth_mode}) {
    const ft::Shape aligned = ft::aligned_reference(model->frame, previous);
    EXPECT_EQ(largest_move(ft::tracking_start(*model, previous, 0), aligned), 0.0f);
  }
  // Along the first mode the start moves with it; along the sixth it stays where K = 0 puts
  // it, but for what the similarity fit of the deviated shape mixes into the first modes.
  const float kept = largest_move(ft::tracking_start(*model, first_mode, 3), ft::aligned_reference(model->frame, first_mode));
  const float not_kept = largest_move(ft::tracking_start(*model, sixth_mode, 3), ft::aligned_reference(model->frame, sixth_mode));
  EXPECT_GT(kept, 1.0f) << kept;
  EXPECT_LT(not_kept, 0.1f * kept) << not_kept << " against " << kept;
}

// TrackMode::start_modes_for: the modes are kept in the frontal view only, and with a yaw
// bound only while the previous fit's estimated yaw is below it (either side).
TEST(TurnedHeads, TheTrackingStartKeepsItsModesOnlyBelowTheYawBound) {
  const auto model = model_file("landmarks68.ftlm");
  const ft::Shape frontal = along_mode(*model, 0, 0.0f);
  ft::Shape turned = frontal, turned_other_way = frontal;
  const float span = turned[16].x - turned[0].x;
  turned[30].x -= 0.25f * span;  // the nose tip moved a quarter of the jaw's width: about 16 degrees
  turned_other_way[30].x += 0.25f * span;
  ASSERT_LT(std::abs(ft::estimated_yaw_deg(frontal)), 5.0f);
  ASSERT_GT(std::abs(ft::estimated_yaw_deg(turned)), 12.0f);
  ft::TrackMode mode;
  mode.start_modes = 2;
  mode.start_modes_below_deg = 0.0f;
  EXPECT_EQ(mode.start_modes_for(turned, ft::FaceView::kFrontal), 2) << "no bound: at any yaw";
  EXPECT_EQ(mode.start_modes_for(frontal, ft::FaceView::kNoseLeft), 0) << "never in a profile view";
  mode.start_modes_below_deg = 10.0f;
  EXPECT_EQ(mode.start_modes_for(frontal, ft::FaceView::kFrontal), 2);
  EXPECT_EQ(mode.start_modes_for(turned, ft::FaceView::kFrontal), 0);
  EXPECT_EQ(mode.start_modes_for(turned_other_way, ft::FaceView::kFrontal), 0);
  mode.start_modes = 0;
  EXPECT_EQ(mode.start_modes_for(frontal, ft::FaceView::kFrontal), 0);
}
