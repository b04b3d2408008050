// The CNN face detector (src/detect/cnn_face_detector.h) with the bundled model:
// a frontal and a profile face from the test data, on both sides, in a frame
// that is not square, on face-free images, and with bad files and options.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/error.h"
#include "detect/cnn_face_detector.h"
#include "landmarks/shape.h"
#include "turned_face.h"

namespace {

struct Face {
  cv::Mat image;
  cv::Rect2f points_box;
};

Face face(const std::string& name, bool mirrored = false) {
  const ft::test::AnnotatedFace a = ft::test::annotated_test_face(name, mirrored);
  EXPECT_FALSE(a.image.empty()) << name;
  return {a.image, ft::bounding_box(a.truth)};
}

ft::CnnFaceDetector bundled() {
  ft::CnnDetectorOptions o;
  o.model_path = std::string(FT_SOURCE_DIR) + "/models/" + ft::kDefaultCnnDetectorModel;
  return ft::CnnFaceDetector(o);
}

cv::Point2f centre_of(const cv::Rect2f& b) { return {b.x + 0.5f * b.width, b.y + 0.5f * b.height}; }

// The best box frames the points as the calibration counts a hit: its centre
// inside their box, its width within 0.7-1.4 of theirs. (On a turned head the
// network centres the visible head; the points' box spans the hidden cheek too.)
void expect_frames(const std::vector<ft::CnnFace>& found, const cv::Rect2f& points_box) {
  ASSERT_FALSE(found.empty());
  const cv::Rect2f& b = found[0].face.box;
  EXPECT_TRUE(points_box.contains(centre_of(b))) << b << " vs " << points_box;
  EXPECT_GT(b.width, 0.7f * points_box.width);
  EXPECT_LT(b.width, 1.4f * points_box.width);
  EXPECT_FLOAT_EQ(b.width, b.height);
  EXPECT_EQ(found[0].face.view, ft::FaceView::kFrontal);  // the box says nothing about the turn
  for (size_t i = 1; i < found.size(); ++i) EXPECT_LE(found[i].score, found[i - 1].score);
}

TEST(CnnFaceDetector, FramesAFrontalFace) {
  ft::CnnFaceDetector d = bundled();
  const Face f = face("lfpw_image_0001");
  expect_frames(d.detect(f.image), f.points_box);
}

TEST(CnnFaceDetector, FramesAFaceTurned60DegreesOnBothSides) {
  ft::CnnFaceDetector d = bundled();
  for (bool mirrored : {false, true}) {
    SCOPED_TRACE(mirrored ? "mirrored" : "as is");
    const Face f = face("aflw_image02615", mirrored);
    expect_frames(d.detect(f.image), f.points_box);
  }
}

// The frame is padded to a square, not stretched: a face placed in a wide and
// in a tall frame is framed where it is.
TEST(CnnFaceDetector, FramesAFaceInAFrameThatIsNotSquare) {
  ft::CnnFaceDetector d = bundled();
  const Face f = face("aflw_image02615");
  for (cv::Size frame : {cv::Size(800, 500), cv::Size(500, 800)}) {
    SCOPED_TRACE(frame.width > frame.height ? "wide" : "tall");
    cv::Mat canvas(frame, CV_8UC1, cv::Scalar(120));
    const cv::Point offset(frame.width - f.image.cols - 10, frame.height - f.image.rows - 20);
    f.image.copyTo(canvas(cv::Rect(offset, f.image.size())));
    cv::Rect2f moved = f.points_box;
    moved.x += static_cast<float>(offset.x);
    moved.y += static_cast<float>(offset.y);
    expect_frames(d.detect(canvas), moved);
  }
}

TEST(CnnFaceDetector, FindsNothingOnFaceFreeImages) {
  ft::CnnFaceDetector d = bundled();
  cv::Mat flat(480, 640, CV_8UC1, cv::Scalar(128));
  EXPECT_TRUE(d.detect(flat).empty());
  cv::Mat noise(480, 640, CV_8UC1);
  cv::setRNGSeed(7);
  cv::randu(noise, 0, 256);
  EXPECT_TRUE(d.detect(noise).empty());
  EXPECT_TRUE(d.detect(cv::Mat()).empty());
  cv::Mat tiny(3, 2, CV_8UC1, cv::Scalar(90));
  EXPECT_TRUE(d.detect(tiny).empty());
}

TEST(CnnFaceDetector, AtMostMaxFacesAboveTheScore) {
  ft::CnnDetectorOptions o;
  o.model_path = std::string(FT_SOURCE_DIR) + "/models/" + ft::kDefaultCnnDetectorModel;
  o.max_faces = 1;
  o.min_score = 0.0f;  // every local maximum counts
  ft::CnnFaceDetector one(o);
  const Face f = face("lfpw_image_0001");
  EXPECT_EQ(one.detect(f.image).size(), 1u);
  o.min_score = 1.0f;  // a score never reaches 1 exactly
  ft::CnnFaceDetector none(o);
  EXPECT_TRUE(none.detect(f.image).empty());
}

ft::Status status_of_construction(const ft::CnnDetectorOptions& o) {
  try {
    ft::CnnFaceDetector d(o);
  } catch (const ft::Error& e) {
    return e.status();
  }
  return ft::Status::kOk;
}

TEST(CnnFaceDetector, RefusesAMissingOrBrokenModelAndBadOptions) {
  ft::CnnDetectorOptions missing;
  missing.model_path = "/nonexistent/detector.onnx";
  EXPECT_EQ(status_of_construction(missing), ft::Status::kNotFound);
  const std::string broken = testing::TempDir() + "broken_detector.onnx";
  std::ofstream(broken) << "not an onnx file";
  ft::CnnDetectorOptions bad_file;
  bad_file.model_path = broken;
  EXPECT_EQ(status_of_construction(bad_file), ft::Status::kBadModel);
  std::remove(broken.c_str());
  ft::CnnDetectorOptions score, count;
  score.min_score = 1.5f;
  count.max_faces = 0;
  EXPECT_EQ(status_of_construction(score), ft::Status::kInvalidArgument);
  EXPECT_EQ(status_of_construction(count), ft::Status::kInvalidArgument);
}

}  // namespace
