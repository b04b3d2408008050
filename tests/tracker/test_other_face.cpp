// The tracker's kernel when the landmark stage hands it another person
// (LandmarkResult::other_face, LandmarkTracker::set_look_for_nearer_face): the
// pose starts over on that face instead of being pulled there from the last one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "landmarks/pts_io.h"
#include "landmarks/shape.h"
#include "tracker/tracker.h"

namespace {

const std::string kFrontal = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";
const std::string kTurned = std::string(FT_TEST_DATA_DIR) + "/aflw_image02615";  // about 61 degrees

ft::LandmarkResult face_result(const ft::Shape& points, bool other_face) {
  ft::LandmarkResult r;
  r.found = true;
  r.confidence = 1.0f;
  r.points = points;
  r.box = ft::bounding_box(points);
  r.visible.fill(1);
  r.other_face = other_face;
  return r;
}

// The kernel's yaw on the first frame of `b` after 30 frames of `a`, with `b`
// marked as another person or not.
float yaw_on_switch(const ft::Shape& a, const ft::Shape& b, bool marked, const cv::Size& size) {
  ft::Tracker tracker{ft::TrackerConfig{}};
  for (int k = 0; k < 30; ++k)
    tracker.push_landmark_result(face_result(a, false), size.width, size.height, (k + 1) * int64_t{33333});
  tracker.push_landmark_result(face_result(b, marked), size.width, size.height, 31 * int64_t{33333});
  return tracker.state().rotation_deg[0];
}

}  // namespace

// A frontal face, then another person turned about 61 degrees: marked as another
// person, the first frame on it reads what a fresh tracker reads there; unmarked,
// the filter carries the frontal face's pose and reads less of the turn.
TEST(OtherFace, AnotherPersonStartsThePoseOver) {
  const cv::Size size(450, 450);  // both photos' size, within 2 px
  const ft::Shape a = ft::read_pts(kFrontal + ".pts"), b = ft::read_pts(kTurned + ".pts");
  ft::Tracker fresh{ft::TrackerConfig{}};
  fresh.push_landmark_result(face_result(b, false), size.width, size.height, 33333);
  const float fresh_yaw = fresh.state().rotation_deg[0];
  const float gap = std::abs(fresh_yaw - yaw_on_switch(a, a, false, size));
  ASSERT_GT(gap, 20.0f) << "the two faces must be turned apart for the test to say anything";
  EXPECT_NEAR(yaw_on_switch(a, b, true, size), fresh_yaw, 0.05f * gap);
  EXPECT_GT(std::abs(yaw_on_switch(a, b, false, size) - fresh_yaw), 0.2f * gap);
}
