// The tracker's glide at the views' hand-over (HandOverGlide, tracker.h): the
// kernel fed a landmark stage whose view changes, with and without the glide.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "landmarks/pts_io.h"
#include "landmarks/shape.h"
#include "tracker/tracker.h"

namespace {

const std::string kFace = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";
constexpr int kBefore = 90, kAfter = 20;

// The kernel's yaw per frame: kBefore frames of `a` in the frontal view, then
// kAfter frames of `b` in a profile view (the same face read by another model).
std::vector<float> kernel_yaws(const ft::HandOverGlide& glide, const ft::Shape& a, const ft::Shape& b,
                               const cv::Size& size) {
  ft::Tracker tracker{ft::TrackerConfig{}};
  tracker.set_hand_over_glide(glide);
  std::vector<float> yaws;
  for (int k = 0; k < kBefore + kAfter; ++k) {
    ft::LandmarkResult r;
    r.found = true;
    r.confidence = 1.0f;
    r.points = k < kBefore ? a : b;
    r.box = ft::bounding_box(r.points);
    r.view = k < kBefore ? ft::FaceView::kFrontal : ft::FaceView::kNoseLeft;
    r.visible.fill(1);
    tracker.push_landmark_result(r, size.width, size.height, static_cast<int64_t>(k + 1) * 33333);
    const ft::TrackState s = tracker.state();
    EXPECT_EQ(s.tracking, ft::Tracking::kTracking) << "frame " << k;
    yaws.push_back(s.rotation_deg[0]);
  }
  return yaws;
}

}  // namespace

// The other model's reading of the same face puts the nose further to one side
// (as the frontal and the profile model read a turned face differently), after
// the shape has registered. Without the glide the kernel's yaw steps at the
// change; with it the step there is small, and both end at the same reading.
// What the glide does in between is why it is off: the kernel all but stops for
// the glide's frames and catches up after them (turned_heads.txt, thirty-fourth
// round).
TEST(HandOverGlide, TheKernelHardlyStepsAtTheChangeAndEndsAtTheSameReading) {
  const cv::Mat image = cv::imread(kFace + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const ft::Shape a = ft::read_pts(kFace + ".pts");
  ft::Shape b = a;
  const float shift = 0.1f * ft::inter_ocular(a);
  for (int i = 27; i <= 35; ++i) b[static_cast<size_t>(i)].x += shift;  // iBUG 27-35: the nose

  const std::vector<float> plain = kernel_yaws({}, a, b, image.size());
  const std::vector<float> glided = kernel_yaws({3.0f, 3}, a, b, image.size());
  const float plain_step = std::abs(plain[kBefore] - plain[kBefore - 1]);
  const float glided_step = std::abs(glided[kBefore] - glided[kBefore - 1]);
  ASSERT_GT(plain_step, 1.0f) << "the nose's shift must move the pose for the test to say anything";
  EXPECT_LT(glided_step, 0.5f * plain_step);
  EXPECT_FLOAT_EQ(glided[kBefore - 1], plain[kBefore - 1]) << "no glide before the change";
  EXPECT_NEAR(glided.back(), plain.back(), 0.5f) << "the same reading once the glide is over";
}

// The jaw-only glide (turned_heads.txt, thirty-fifth round): at the change the
// other model's reading moves the nose (the head turned) and places the jaw
// elsewhere (the models' outlines differ). With the jaw's noise glided the
// kernel still follows the inner points at the change (the glide of every
// point all but stops it) but takes less of the jaw's pull, and once the
// glide is over it reads as without it.
TEST(HandOverGlide, AJawOnlyGlideFollowsTheInnerPointsAndHoldsBackTheJaw) {
  const cv::Mat image = cv::imread(kFace + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty());
  const ft::Shape a = ft::read_pts(kFace + ".pts");
  const float iod = ft::inter_ocular(a);
  ft::Shape nose_moved = a;
  for (int i = 27; i <= 35; ++i) nose_moved[static_cast<size_t>(i)].x += 0.2f * iod;  // iBUG 27-35: the nose
  ft::Shape jaw_too = nose_moved;
  for (int i = 0; i <= 16; ++i) jaw_too[static_cast<size_t>(i)].x -= 0.15f * iod;  // the jaw outline

  // Steps signed so that the nose's own step is positive.
  const std::vector<float> nose_only = kernel_yaws({}, a, nose_moved, image.size());
  const float sign = nose_only[kBefore] > nose_only[kBefore - 1] ? 1.0f : -1.0f;
  auto step_at_change = [&](const std::vector<float>& yaws) { return sign * (yaws[kBefore] - yaws[kBefore - 1]); };
  const float nose_step = step_at_change(nose_only);
  const std::vector<float> plain = kernel_yaws({}, a, jaw_too, image.size());
  const std::vector<float> glided = kernel_yaws({10.0f, 10, true}, a, jaw_too, image.size());
  const float jaw_pull = step_at_change(plain) - nose_step;
  ASSERT_GT(nose_step, 1.0f) << "the nose's shift must move the pose for the test to say anything";
  ASSERT_GT(jaw_pull, 1.0f) << "the jaw's shift must move the pose for the test to say anything";
  EXPECT_GT(step_at_change(glided), 0.5f * nose_step) << "the kernel follows the inner points at the change";
  EXPECT_LT(step_at_change(glided), step_at_change(plain) - 0.3f * jaw_pull) << "less of the jaw's pull";
  EXPECT_NEAR(glided.back(), plain.back(), 0.5f) << "the same reading once the glide is over";
}
