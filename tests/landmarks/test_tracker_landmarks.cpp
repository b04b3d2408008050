// The landmark stage behind the C ABI: ft_push_frame fills landmarks, face box,
// confidence, detected and tracking; ft_reset forgets the face; a missing or
// corrupt landmark model makes ft_create fail with a clear status and message.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "../push_gray.h"
#include "facetrack.h"

namespace {

const std::string kFace = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001.jpg";

struct Handle {
  ft_tracker* t = nullptr;
  ~Handle() { ft_destroy(t); }
};

using ft::test::push_gray;

TEST(TrackerLandmarks, FaceIsDetectedThenTrackedAndResetDetectsAgain) {
  Handle h;
  ASSERT_EQ(ft_create(nullptr, &h.t), FT_OK) << ft_last_error();
  cv::Mat img = cv::imread(kFace, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << kFace;
  ft_state s1 = push_gray(h.t, img, 1000);
  EXPECT_EQ(s1.tracking, FT_TRACKING_TRACKING);
  EXPECT_EQ(s1.detected, 1);
  EXPECT_GE(s1.confidence, 0.5f);
  EXPECT_GT(s1.face_box[2], 50.0f);
  for (const auto& p : s1.landmarks) {
    EXPECT_GT(p[0], 0.0f);
    EXPECT_LT(p[0], static_cast<float>(img.cols));
  }
  ft_stats st;
  st.struct_size = sizeof(st);
  ASSERT_EQ(ft_get_stats(h.t, &st), FT_OK);
  EXPECT_GT(st.detect_ms, 0.0);
  EXPECT_GT(st.landmarks_ms, 0.0);
  EXPECT_EQ(st.detections, 1u);

  ft_state s2 = push_gray(h.t, img, 2000);  // tracking mode: no detector
  EXPECT_EQ(s2.tracking, FT_TRACKING_TRACKING);
  EXPECT_EQ(s2.detected, 0);

  ASSERT_EQ(ft_reset(h.t), FT_OK);
  ft_state s3 = push_gray(h.t, img, 3000);
  EXPECT_EQ(s3.detected, 1);
}

// A head turned about 61 degrees (AFLW2000 image02615), pushed as a still:
// ft_create's default models and searches find it within one search cycle,
// keep it without the detector on every later frame, and flag the far jaw
// end as hidden while the near one is seen.
TEST(TrackerLandmarks, ATurnedHeadIsFoundAndKeptByTheDefaultModels) {
  Handle h;
  ASSERT_EQ(ft_create(nullptr, &h.t), FT_OK) << ft_last_error();
  const std::string face = std::string(FT_TEST_DATA_DIR) + "/aflw_image02615.jpg";
  cv::Mat img = cv::imread(face, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(img.empty()) << face;
  int first = -1;
  for (int k = 0; k < 6 && first < 0; ++k)
    if (push_gray(h.t, img, 1000 + 40000 * k).tracking == FT_TRACKING_TRACKING) first = k;
  ASSERT_GE(first, 0) << "not found in a search cycle";
  for (int k = first + 1; k < first + 31; ++k) {
    const ft_state s = push_gray(h.t, img, 1000 + 40000 * k);
    ASSERT_EQ(s.tracking, FT_TRACKING_TRACKING) << "lost on frame " << k;
    EXPECT_EQ(s.detected, 0) << "frame " << k;
    EXPECT_EQ(s.landmark_visible[16], 1);  // the near jaw end (the nose points to the image left)
    EXPECT_EQ(s.landmark_visible[0], 0);   // the far one, behind the cheek
  }
}

TEST(TrackerLandmarks, BlankFrameSearchesWithZeroLandmarks) {
  Handle h;
  ASSERT_EQ(ft_create(nullptr, &h.t), FT_OK) << ft_last_error();
  cv::Mat blank(240, 320, CV_8UC1, cv::Scalar(100));
  ft_state s = push_gray(h.t, blank, 1000);
  EXPECT_EQ(s.tracking, FT_TRACKING_SEARCHING);
  EXPECT_EQ(s.detected, 1);
  EXPECT_EQ(s.confidence, 0.0f);
  for (const auto& p : s.landmarks) EXPECT_EQ(p[0] + p[1], 0.0f);
  for (float v : s.face_box) EXPECT_EQ(v, 0.0f);
}

TEST(TrackerLandmarks, MissingModelIsNotFound) {
  ft_config c;
  ft_config_init(&c);
  c.landmark_model_path = "/nonexistent/landmarks68.ftlm";
  ft_tracker* t = nullptr;
  EXPECT_EQ(ft_create(&c, &t), FT_ERR_NOT_FOUND);
  EXPECT_EQ(t, nullptr);
  EXPECT_NE(std::string(ft_last_error()).find("landmark model"), std::string::npos) << ft_last_error();
}

TEST(TrackerLandmarks, CorruptModelIsBadModel) {
  std::string path = (std::filesystem::temp_directory_path() / "ft_test_corrupt.ftlm").string();
  {
    std::ifstream in(std::string(FT_SOURCE_DIR) + "/models/landmarks68.ftlm", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_GT(bytes.size(), 1000u);
    bytes[bytes.size() / 3] ^= 0x01;
    std::ofstream(path, std::ios::binary) << bytes;
  }
  ft_config c;
  ft_config_init(&c);
  c.landmark_model_path = path.c_str();
  ft_tracker* t = nullptr;
  EXPECT_EQ(ft_create(&c, &t), FT_ERR_BAD_MODEL);
  EXPECT_NE(std::string(ft_last_error()).find("checksum"), std::string::npos) << ft_last_error();
  std::filesystem::remove(path);
}

TEST(TrackerLandmarks, MissingDetectorCascadeIsNotFound) {
  ft_config c;
  ft_config_init(&c);
  c.detector_path = "/nonexistent/cascade.xml";
  ft_tracker* t = nullptr;
  EXPECT_EQ(ft_create(&c, &t), FT_ERR_NOT_FOUND);
  EXPECT_NE(std::string(ft_last_error()).find("cascade"), std::string::npos) << ft_last_error();
}

}  // namespace
