// The face detector on a real face: the upright search, the search for tilted
// heads (the image turned before the cascade runs, boxes turned back), the
// search near a hint, and the refusals of bad options.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "detect/face_detector.h"
#include "turned_face.h"

namespace {

constexpr float kDeg = 0.017453292f;

// The turned test face with its points' centre and eye distance.
struct TurnedFace {
  cv::Mat image;
  cv::Point2f centre;  // of the annotated points
  float iod = 0.0f;    // outer eye corners
};

TurnedFace turned_face(float roll) {
  ft::test::TurnedFace t = ft::test::turned_test_face(roll);
  EXPECT_FALSE(t.image.empty());
  TurnedFace out;
  out.image = t.image;
  cv::Point2f sum(0, 0);
  for (const auto& p : t.truth) sum += p;
  out.centre = sum * (1.0f / static_cast<float>(ft::kShapePoints));
  out.iod = static_cast<float>(cv::norm(t.truth[36] - t.truth[45]));
  return out;
}

ft::FaceDetector make_detector() {
  ft::DetectorOptions o;
  return ft::FaceDetector(o);
}

cv::Point2f centre_of(const cv::Rect2f& r) { return {r.x + 0.5f * r.width, r.y + 0.5f * r.height}; }

// A box on the face: centred within a third of the eye distance, 1-4 eye distances wide.
bool on_face(const cv::Rect2f& box, const TurnedFace& f) {
  return cv::norm(centre_of(box) - f.centre) < f.iod / 3.0f && box.width > f.iod && box.width < 4.0f * f.iod;
}

TEST(FaceDetector, FindsTheUprightFace) {
  TurnedFace f = turned_face(0.0f);
  ft::FaceDetector d = make_detector();
  auto boxes = d.detect(f.image);
  ASSERT_FALSE(boxes.empty());
  EXPECT_TRUE(on_face(cv::Rect2f(boxes[0]), f));
  for (size_t i = 1; i < boxes.size(); ++i) EXPECT_GE(boxes[i - 1].area(), boxes[i].area());  // largest first
}

TEST(FaceDetector, TiltedSearchAtRollZeroGivesTheUprightBoxes) {
  TurnedFace f = turned_face(0.0f);
  ft::FaceDetector d = make_detector();
  auto upright = d.detect(f.image);
  auto tilted = d.detect_tilted(f.image, 0.0f);
  ASSERT_EQ(upright.size(), tilted.size());
  for (size_t i = 0; i < upright.size(); ++i) {
    EXPECT_EQ(tilted[i].roll_rad, 0.0f);
    EXPECT_NEAR(tilted[i].box.x, upright[i].x, 1.0f);
    EXPECT_NEAR(tilted[i].box.y, upright[i].y, 1.0f);
    EXPECT_NEAR(tilted[i].box.width, upright[i].width, 1.0f);
  }
}

// A head tilted by 30 degrees is beyond the frontal cascade: the upright search
// misses it, the search turned by 15 degrees the same way finds it and maps its
// box back onto the face, and the search turned the other way (45 degrees off) does not.
TEST(FaceDetector, FindsAHeadTiltedBy30DegreesOnlyTurnedTheSameWay) {
  for (float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign > 0 ? "tilted clockwise on screen" : "tilted anticlockwise on screen");
    TurnedFace f = turned_face(sign * 30.0f * kDeg);
    ft::FaceDetector d = make_detector();
    for (const cv::Rect& b : d.detect(f.image)) EXPECT_FALSE(on_face(cv::Rect2f(b), f));
    auto same_way = d.detect_tilted(f.image, sign * 15.0f * kDeg);
    ASSERT_FALSE(same_way.empty());
    EXPECT_TRUE(on_face(same_way[0].box, f));
    EXPECT_FLOAT_EQ(same_way[0].roll_rad, sign * 15.0f * kDeg);
    for (const auto& b : d.detect_tilted(f.image, -sign * 15.0f * kDeg)) EXPECT_FALSE(on_face(b.box, f));
  }
}

TEST(FaceDetector, TiltedSearchNearAHintFindsTheFace) {
  TurnedFace f = turned_face(30.0f * kDeg);
  ft::FaceDetector d = make_detector();
  const float side = 1.8f * f.iod;
  cv::Rect hint(static_cast<int>(f.centre.x - side / 2), static_cast<int>(f.centre.y - side / 2), static_cast<int>(side),
                static_cast<int>(side));
  auto near = d.detect_tilted(f.image, 15.0f * kDeg, &hint);
  ASSERT_FALSE(near.empty());
  EXPECT_TRUE(on_face(near[0].box, f));
}

TEST(FaceDetector, ImagesSmallerThanTheSmallestFaceGiveNoBoxes) {
  ft::FaceDetector d = make_detector();
  cv::Mat tiny(40, 40, CV_8UC1, cv::Scalar(90));
  EXPECT_TRUE(d.detect(tiny).empty());
  EXPECT_TRUE(d.detect_tilted(tiny, 15.0f * kDeg).empty());
}

TEST(FaceDetector, RefusesAMissingCascadeAndBadOptions) {
  ft::DetectorOptions missing, missing_profile;
  missing.cascade_path = "/nonexistent/cascade.xml";
  missing_profile.profile_cascade_path = "/nonexistent/profile.xml";
  for (const ft::DetectorOptions& o : {missing, missing_profile}) {
    try {
      ft::FaceDetector d(o);
      FAIL() << "a missing cascade was accepted";
    } catch (const ft::Error& e) {
      EXPECT_EQ(e.status(), ft::Status::kNotFound);
    }
  }
  ft::DetectorOptions small;
  small.min_face_px = 8;
  EXPECT_THROW(ft::FaceDetector{small}, ft::Error);
  ft::DetectorOptions step;
  step.scale_step = 1.0;
  EXPECT_THROW(ft::FaceDetector{step}, ft::Error);
  ft::DetectorOptions profile_step, profile_face;
  profile_step.profile_step = 2.5;
  profile_face.profile_min_face_px = -1;
  EXPECT_THROW(ft::FaceDetector{profile_step}, ft::Error);
  EXPECT_THROW(ft::FaceDetector{profile_face}, ft::Error);
}

}  // namespace

namespace {

// A face turned about 61 degrees, its nose to the image's left (AFLW2000, tests/data).
struct ProfileFace {
  cv::Mat image;
  cv::Rect2f truth_box;  // of the annotated points
};

ProfileFace profile_face(bool mirrored) {
  const ft::test::AnnotatedFace a = ft::test::annotated_test_face("aflw_image02615", mirrored);
  EXPECT_FALSE(a.image.empty());
  return {a.image, ft::bounding_box(a.truth)};
}

ft::FaceDetector make_profile_detector() {
  ft::DetectorOptions o;
  o.profile_cascade_path = ft::default_profile_cascade_path();
  return ft::FaceDetector(o);
}

// The box's centre within the annotated points' box.
bool on_profile_face(const cv::Rect2f& box, const ProfileFace& f) { return f.truth_box.contains(centre_of(box)); }

}  // namespace

TEST(FaceDetector, ProfileSearchFindsATurnedFaceOnBothSidesWithItsView) {
  ASSERT_FALSE(ft::default_profile_cascade_path().empty()) << "opencv-data's profile cascade";
  ft::FaceDetector d = make_profile_detector();
  ASSERT_TRUE(d.has_profile());
  for (bool mirrored : {false, true}) {
    ProfileFace f = profile_face(mirrored);
    EXPECT_TRUE(d.detect(f.image).empty()) << "the frontal cascade misses it (why the profile search exists)";
    auto boxes = d.detect_profile(f.image);
    ASSERT_FALSE(boxes.empty()) << (mirrored ? "mirrored" : "as it is");
    EXPECT_TRUE(on_profile_face(boxes[0].box, f));
    EXPECT_EQ(boxes[0].view, mirrored ? ft::FaceView::kNoseRight : ft::FaceView::kNoseLeft);
    for (size_t i = 1; i < boxes.size(); ++i) EXPECT_GE(boxes[i - 1].box.area(), boxes[i].box.area());
  }
}

TEST(FaceDetector, ProfileSearchNearAHintAndWithoutAProfileCascade) {
  ProfileFace f = profile_face(false);
  ft::FaceDetector d = make_profile_detector();
  const cv::Rect hint(f.truth_box);
  auto near = d.detect_profile(f.image, &hint);
  ASSERT_FALSE(near.empty());
  EXPECT_TRUE(on_profile_face(near[0].box, f));
  ft::FaceDetector frontal_only = make_detector();
  EXPECT_FALSE(frontal_only.has_profile());
  EXPECT_TRUE(frontal_only.detect_profile(f.image).empty());
  EXPECT_TRUE(d.detect_profile(cv::Mat(40, 40, CV_8UC1, cv::Scalar(128))).empty());  // smaller than a face
}

// The tracker's profile settings (a 1.5 times larger smallest face, the upright
// search's two passes) and one pass at 1.1 still find the turned face on both
// sides; a smallest face larger than the face keeps every whole-frame box at
// least that size, while the search near a hint (sized by the hint) still finds it.
TEST(FaceDetector, ProfileSearchWithItsOwnSmallestFaceAndStep) {
  ft::DetectorOptions o;
  o.profile_cascade_path = ft::default_profile_cascade_path();
  o.profile_min_face_px = 90;
  for (double step : {0.0, 1.1}) {
    o.profile_step = step;
    ft::FaceDetector d(o);
    for (bool mirrored : {false, true}) {
      ProfileFace f = profile_face(mirrored);
      auto boxes = d.detect_profile(f.image);
      ASSERT_FALSE(boxes.empty()) << (mirrored ? "mirrored" : "as it is") << ", step " << step;
      EXPECT_TRUE(on_profile_face(boxes[0].box, f));
      EXPECT_EQ(boxes[0].view, mirrored ? ft::FaceView::kNoseRight : ft::FaceView::kNoseLeft);
    }
  }
  ProfileFace f = profile_face(false);
  o.profile_step = 0.0;
  o.profile_min_face_px = static_cast<int>(2.0f * f.truth_box.width);
  ft::FaceDetector large(o);
  for (const ft::FaceBox& b : large.detect_profile(f.image)) EXPECT_GE(b.box.width, static_cast<float>(o.profile_min_face_px) - 1.0f);
  const cv::Rect hint(f.truth_box);
  auto near = large.detect_profile(f.image, &hint);
  ASSERT_FALSE(near.empty());
  EXPECT_TRUE(on_profile_face(near[0].box, f));
}
