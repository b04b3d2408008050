// Test faces with their annotation. turned_test_face: the test face (tests/data/lfpw_image_0001) turned about the image centre so
// that its eye line lies at `roll` (x right, y down: positive turns x towards
// y), with its annotation turned the same way: a tilted head with known
// landmarks, for the detector's and the landmark tracker's tilted searches.
#pragma once

#include <cmath>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "landmarks/pts_io.h"
#include "landmarks/shape.h"

namespace ft::test {

struct TurnedFace {
  cv::Mat image;
  Shape truth;
};

inline TurnedFace turned_test_face(float roll) {
  const std::string face = std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001";
  cv::Mat img = cv::imread(face + ".jpg", cv::IMREAD_GRAYSCALE);
  TurnedFace out;
  out.truth = read_pts(face + ".pts");
  const cv::Point2f c(0.5f * static_cast<float>(img.cols - 1), 0.5f * static_cast<float>(img.rows - 1));
  const float co = std::cos(roll), si = std::sin(roll);
  const cv::Matx23f m(co, -si, c.x - co * c.x + si * c.y, si, co, c.y - si * c.x - co * c.y);
  if (!img.empty()) cv::warpAffine(img, out.image, m, img.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  for (auto& p : out.truth) p = {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
  return out;
}

// A face of the test data (tests/data/NAME.jpg + NAME.pts) in gray, as it is or
// mirrored left-right with its annotation (the left/right points swapped).
struct AnnotatedFace {
  cv::Mat image;
  Shape truth;
};

inline AnnotatedFace annotated_test_face(const std::string& name, bool mirrored = false) {
  const std::string base = std::string(FT_TEST_DATA_DIR) + "/" + name;
  AnnotatedFace f{cv::imread(base + ".jpg", cv::IMREAD_GRAYSCALE), read_pts(base + ".pts")};
  if (mirrored && !f.image.empty()) {
    cv::flip(f.image, f.image, 1);
    f.truth = mirror_shape(f.truth, f.image.cols);
  }
  return f;
}

}  // namespace ft::test
