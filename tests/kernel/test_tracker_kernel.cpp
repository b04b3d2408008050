// The 3D kernel behind ft_push_frame: after the landmark stage finds a face,
// the tracker fits Candide-3 to its points (noise = the landmark model's
// measured residuals); the pose agrees with a fit to the annotated points of
// the same face; a frame without a face reports SEARCHING with zero pose; a turned
// face only the colour CNN pass finds is found in BGR frames, not in gray ones;
// pushed landmarks say where their jaw is (ft_landmarks.jaw_convention).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "facetrack.h"
#include "../push_gray.h"

namespace {

using ft::test::push_image;
using ft::test::state_of;

const std::string kFace = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";

struct Handle {
  ft_tracker* t = nullptr;
  ~Handle() { ft_destroy(t); }
};

// The annotated 68 points (300-W .pts, 1-based) as ft_landmarks.
bool annotated(const std::string& pts_path, int width, int height, ft_landmarks& lm) {
  ft_landmarks_init(&lm);
  std::ifstream in(pts_path);
  std::string word;
  while (in >> word && word != "{") {
  }
  for (auto& p : lm.points) {
    if (!(in >> p[0] >> p[1])) return false;
    p[0] -= 1.0f;
    p[1] -= 1.0f;
  }
  lm.image_width = width;
  lm.image_height = height;
  return true;
}

TEST(TrackerKernel, PushFrameFitsTheModelToTheLandmarkStagesPoints) {
  cv::Mat img = cv::imread(kFace + ".jpg", cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty()) << kFace;
  Handle frames, points;
  ASSERT_EQ(ft_create(nullptr, &frames.t), FT_OK) << ft_last_error();
  ASSERT_EQ(ft_create(nullptr, &points.t), FT_OK) << ft_last_error();
  ft_landmarks lm;
  ASSERT_TRUE(annotated(kFace + ".pts", img.cols, img.rows, lm));

  ft_state s{};
  for (int k = 0; k < 70; ++k) {  // the still face as a 30 fps sequence
    const int64_t ts = 1000000 + 33333LL * k;
    s = push_image(frames.t, img, FT_PIXEL_BGR24, ts);
    ASSERT_EQ(s.tracking, FT_TRACKING_TRACKING) << "frame " << k;
    lm.timestamp_us = ts;
    ASSERT_EQ(ft_push_landmarks(points.t, &lm), FT_OK) << ft_tracker_error(points.t);
  }
  const ft_state truth = state_of(points.t);
  ASSERT_EQ(truth.tracking, FT_TRACKING_TRACKING);
  EXPECT_EQ(s.shape_registered, 1);
  // The frame path reports the landmark model's level reference (src/tracker/tracker.cpp,
  // kLandmarkModelLevelPitchDeg: b cos^2(yaw) lower pitch, docs/kernel.md "Real faces");
  // pushed points of unknown origin do not. The fits are compared without it (the face
  // is near-frontal, so the offset is a pitch offset to within a few hundredths).
  constexpr double kLandmarkModelLevelPitchDeg = 3.47;
  const double yaw_rad = s.rotation_deg[0] * M_PI / 180.0;
  const float level_deg = static_cast<float>(kLandmarkModelLevelPitchDeg * std::cos(yaw_rad) * std::cos(yaw_rad));
  const float fitted[3] = {s.rotation_deg[0], s.rotation_deg[1] + level_deg, s.rotation_deg[2]};
  // Neither fit is a label: the bound is how far two estimates of one unlabelled
  // face may part. Pitch gets 8 degrees, since the pushed points' brows weigh less
  // (KernelConfig::unknown_origin_brow_scale, bench/kernel/pose_cv.txt thirteenth
  // round), which moves this face's pushed pitch by +2.4 (the two read 5.1 apart before, 7.5 since).
  constexpr double kBoundDeg[3] = {6.0, 8.0, 6.0};
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(std::isfinite(s.rotation_deg[k]));
    EXPECT_NEAR(fitted[k], truth.rotation_deg[k], kBoundDeg[k]) << "axis " << k;
    EXPECT_GT(s.rotation_std_deg[k], 0.0f) << k;
  }
  EXPECT_NEAR(s.translation_mm[2], truth.translation_mm[2], 0.15f * truth.translation_mm[2]);
  EXPECT_GT(s.mouth_width_mm, 20.0f);
  EXPECT_GT(s.confidence, 0.5f);  // the landmark stage's confidence, kept
  ft_stats st;
  st.struct_size = sizeof(st);
  ASSERT_EQ(ft_get_stats(frames.t, &st), FT_OK);
  EXPECT_GT(st.kernel_ms, 0.0);
  EXPECT_GE(st.total_ms, st.kernel_ms + st.landmarks_ms);

  // No face: the landmark stage searches and every pose field is zero.
  cv::Mat blank(img.size(), CV_8UC3, cv::Scalar(128, 128, 128));
  s = push_image(frames.t, blank, FT_PIXEL_BGR24, 1000000 + 33333LL * 70);
  EXPECT_EQ(s.tracking, FT_TRACKING_SEARCHING);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(s.rotation_deg[k], 0.0f);
    EXPECT_EQ(s.translation_mm[k], 0.0f);
    EXPECT_EQ(s.rotation_std_deg[k], 0.0f);
  }
  EXPECT_EQ(s.quaternion[0], 0.0f);
  EXPECT_EQ(s.mouth_width_mm, 0.0f);
  EXPECT_EQ(s.shape_registered, 1);  // the person is kept across a loss
  // The face again: a cold start, tracked on its first frame.
  s = push_image(frames.t, img, FT_PIXEL_BGR24, 1000000 + 33333LL * 71);
  EXPECT_EQ(s.tracking, FT_TRACKING_TRACKING);
  EXPECT_NEAR(s.rotation_deg[0], truth.rotation_deg[0], 8.0);
}


// ft_push_frame hands the landmark stage the frame's colour (image/colour_image.h):
// this face turned about 63 degrees (tests/data/aflw_image01846) is found within the
// search cycle in BGR24 frames, and not in the same photo as GRAY8 frames.
TEST(TrackerKernel, ATurnedFaceIsFoundInColourFramesNotInTheirGray) {
  const std::string face = std::string(FT_TEST_DATA_DIR) + "/aflw_image01846";
  cv::Mat bgr = cv::imread(face + ".jpg", cv::IMREAD_COLOR), gray = cv::imread(face + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(bgr.empty()) << face;
  Handle colour, mono;
  ASSERT_EQ(ft_create(nullptr, &colour.t), FT_OK) << ft_last_error();
  ASSERT_EQ(ft_create(nullptr, &mono.t), FT_OK) << ft_last_error();
  bool found_in_colour = false, found_in_gray = false;
  for (int k = 0; k < 12; ++k) {
    const int64_t ts = 1000000 + 33333LL * k;
    found_in_colour |= push_image(colour.t, bgr, FT_PIXEL_BGR24, ts).tracking == FT_TRACKING_TRACKING;
    found_in_gray |= push_image(mono.t, gray, FT_PIXEL_GRAY8, ts).tracking == FT_TRACKING_TRACKING;
  }
  EXPECT_TRUE(found_in_colour);
  EXPECT_FALSE(found_in_gray);
}

// A frame stamped with its arrival time (timestamp_us = 0) followed by one with a
// small explicit timestamp: refused, and the message says why the earlier one is large.
TEST(TrackerKernel, ATimestampBeforeAnArrivalStampedFrameSaysSo) {
  cv::Mat img = cv::imread(kFace + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << kFace;
  Handle h;
  ASSERT_EQ(ft_create(nullptr, &h.t), FT_OK) << ft_last_error();
  ft_landmarks lm;
  ASSERT_TRUE(annotated(kFace + ".pts", img.cols, img.rows, lm));
  lm.timestamp_us = 0;
  ASSERT_EQ(ft_push_landmarks(h.t, &lm), FT_OK) << ft_tracker_error(h.t);
  lm.timestamp_us = 41666;
  EXPECT_EQ(ft_push_landmarks(h.t, &lm), FT_ERR_INVALID_ARGUMENT);
  const std::string message = ft_tracker_error(h.t);
  EXPECT_NE(message.find("is not after the previous frame's"), std::string::npos) << message;
  EXPECT_NE(message.find("stamped with its arrival time"), std::string::npos) << message;
  // Explicit timestamps throughout: the plain message.
  Handle e;
  ASSERT_EQ(ft_create(nullptr, &e.t), FT_OK);
  lm.timestamp_us = 100000;
  ASSERT_EQ(ft_push_landmarks(e.t, &lm), FT_OK);
  lm.timestamp_us = 41666;
  EXPECT_EQ(ft_push_landmarks(e.t, &lm), FT_ERR_INVALID_ARGUMENT);
  EXPECT_EQ(std::string(ft_tracker_error(e.t)).find("arrival"), std::string::npos) << ft_tracker_error(e.t);
}

// The pose of the annotated face after 10 pushes of its points with `jaw`, and
// the call's status on every push.
ft_status push_annotated(ft_landmarks lm, int32_t jaw, ft_state& out) {
  Handle h;
  if (ft_create(nullptr, &h.t) != FT_OK) return FT_ERR_INTERNAL;
  lm.jaw_convention = jaw;
  for (int k = 1; k <= 10; ++k) {
    lm.timestamp_us = k * 40000;
    const ft_status s = ft_push_landmarks(h.t, &lm);
    if (s != FT_OK) return s;
  }
  out = state_of(h.t);
  return FT_OK;
}

// ft_landmarks.jaw_convention (appended): a caller's older struct, without it, is
// taken as FT_JAW_OUTLINE; FT_JAW_SURFACE weighs the jaw otherwise (the same points
// fit to another pose); an unknown value is refused by name.
TEST(TrackerKernel, PushedLandmarksSayWhereTheirJawIs) {
  cv::Mat img = cv::imread(kFace + ".jpg", cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << kFace;
  ft_landmarks lm;
  ASSERT_TRUE(annotated(kFace + ".pts", img.cols, img.rows, lm));
  ft_state outline{}, older{}, surface{};
  ASSERT_EQ(push_annotated(lm, FT_JAW_OUTLINE, outline), FT_OK);
  ft_landmarks old_layout = lm;
  old_layout.struct_size = static_cast<uint32_t>(offsetof(ft_landmarks, jaw_convention));
  ASSERT_EQ(push_annotated(old_layout, FT_JAW_SURFACE, older), FT_OK);  // past its struct_size: not read
  ASSERT_EQ(push_annotated(lm, FT_JAW_SURFACE, surface), FT_OK);
  ASSERT_EQ(outline.tracking, FT_TRACKING_TRACKING);
  ASSERT_EQ(surface.tracking, FT_TRACKING_TRACKING);
  for (int a = 0; a < 3; ++a) EXPECT_EQ(older.rotation_deg[a], outline.rotation_deg[a]) << "axis " << a;
  double moved = 0;
  for (int a = 0; a < 3; ++a) moved = std::max(moved, std::abs(double(surface.rotation_deg[a] - outline.rotation_deg[a])));
  EXPECT_GT(moved, 0.01) << "the surface jaw is weighed as the outline one";
  EXPECT_LT(moved, 10.0) << "the same near-frontal face";

  Handle h;
  ASSERT_EQ(ft_create(nullptr, &h.t), FT_OK);
  lm.jaw_convention = 2;
  EXPECT_EQ(ft_push_landmarks(h.t, &lm), FT_ERR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(ft_tracker_error(h.t)).find("jaw_convention"), std::string::npos) << ft_tracker_error(h.t);
  old_layout.struct_size = static_cast<uint32_t>(offsetof(ft_landmarks, timestamp_us));  // older than any layout
  EXPECT_EQ(ft_push_landmarks(h.t, &old_layout), FT_ERR_STRUCT_SIZE);
}

}  // namespace
