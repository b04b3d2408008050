// The trainer's webcam look (photometric.h): each part of a jitter does what it
// says on a test face, an identity jitter changes nothing, a jitter is
// repeatable, and draws stay within the documented ranges.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "landmarks/photometric.h"

namespace {

cv::Mat test_face() {
  cv::Mat gray = cv::imread(std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001.jpg", cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(gray.empty());
  return gray;
}

double gradient_energy(const cv::Mat& gray) {
  cv::Mat dx;
  cv::Sobel(gray, dx, CV_32F, 1, 0);
  return cv::norm(dx, cv::NORM_L2SQR) / static_cast<double>(gray.total());
}

double stddev(const cv::Mat& gray) {
  cv::Scalar mean, sd;
  cv::meanStdDev(gray, mean, sd);
  return sd[0];
}

cv::Mat jittered(const cv::Mat& in, const ft::PhotometricJitter& j) {
  cv::Mat out;
  ft::apply_photometric_jitter(in, j, out);
  EXPECT_EQ(out.size(), in.size());
  EXPECT_EQ(out.type(), CV_8UC1);
  return out;
}

TEST(Photometric, AnIdentityJitterChangesNothing) {
  const cv::Mat face = test_face();
  EXPECT_EQ(cv::norm(jittered(face, {}), face, cv::NORM_INF), 0.0);
}

TEST(Photometric, BlurRemovesDetail) {
  const cv::Mat face = test_face();
  ft::PhotometricJitter j;
  j.blur_sigma = 1.5f;
  EXPECT_LT(gradient_energy(jittered(face, j)), 0.7 * gradient_energy(face));
}

// The trainer's face regions are often views (of the photo, or of a buffer whose
// margin row is never written): what lies outside the view must not matter.
TEST(Photometric, AViewIsJitteredAsItsOwnPixelsAlone) {
  const cv::Mat face = test_face();
  cv::Mat parent = face.clone();
  const cv::Rect inner(20, 20, face.cols - 40, face.rows - 40);
  ft::PhotometricJitter j;
  j.blur_sigma = 1.5f;
  j.jpeg_quality = 60;
  j.noise_sigma = 3.0f;
  const cv::Mat expected = jittered(face(inner).clone(), j);
  parent.setTo(cv::Scalar(255));
  face(inner).copyTo(parent(inner));  // the same view, other pixels around it
  EXPECT_EQ(cv::norm(jittered(parent(inner), j), expected, cv::NORM_INF), 0.0);
}

TEST(Photometric, ContrastBrightnessAndGammaActOnTheGrayLevels) {
  const cv::Mat face = test_face();
  ft::PhotometricJitter low;
  low.contrast = 0.5f;
  EXPECT_NEAR(stddev(jittered(face, low)), 0.5 * stddev(face), 0.05 * stddev(face));
  ft::PhotometricJitter brighter;
  brighter.brightness = 20.0f;
  EXPECT_GT(cv::mean(jittered(face, brighter))[0], cv::mean(face)[0] + 15.0);
  ft::PhotometricJitter darker;
  darker.gamma = 1.6f;  // (v / 255)^1.6 < v / 255 for mid grays
  EXPECT_LT(cv::mean(jittered(face, darker))[0], cv::mean(face)[0] - 10.0);
}

TEST(Photometric, NoiseHasTheRequestedSpreadAndItsOwnSeed) {
  const cv::Mat flat(120, 160, CV_8UC1, cv::Scalar(128));
  ft::PhotometricJitter j;
  j.noise_sigma = 5.0f;
  j.noise_seed = 7;
  const cv::Mat a = jittered(flat, j);
  EXPECT_NEAR(stddev(a), 5.0, 0.5);
  EXPECT_EQ(cv::norm(jittered(flat, j), a, cv::NORM_INF), 0.0);  // repeatable
  j.noise_seed = 8;
  EXPECT_GT(cv::norm(jittered(flat, j), a, cv::NORM_INF), 0.0);
}

TEST(Photometric, JpegChangesTheImageLittle) {
  const cv::Mat face = test_face();
  ft::PhotometricJitter j;
  j.jpeg_quality = 30;
  const cv::Mat out = jittered(face, j);
  const double rms = cv::norm(out, face, cv::NORM_L2) / std::sqrt(static_cast<double>(face.total()));
  EXPECT_GT(rms, 0.5);
  EXPECT_LT(rms, 8.0);
}

TEST(Photometric, DrawsStayInTheirRanges) {
  std::mt19937 rng(3);
  int with_jpeg = 0;
  const int draws = 2000;
  for (int i = 0; i < draws; ++i) {
    const ft::PhotometricJitter j = ft::draw_photometric_jitter(rng);
    EXPECT_GE(j.blur_sigma, 0.0f);
    EXPECT_LE(j.blur_sigma, 1.5f);
    EXPECT_GE(j.contrast, 0.5f);
    EXPECT_LE(j.contrast, 1.0f);
    EXPECT_LE(std::fabs(j.brightness), 25.0f);
    EXPECT_GE(j.gamma, 0.6f - 1e-5f);
    EXPECT_LE(j.gamma, 1.6f + 1e-5f);
    EXPECT_GE(j.noise_sigma, 0.0f);
    EXPECT_LE(j.noise_sigma, 6.0f);
    if (j.jpeg_quality != 0) {
      ++with_jpeg;
      EXPECT_GE(j.jpeg_quality, 30);
      EXPECT_LE(j.jpeg_quality, 90);
    }
  }
  EXPECT_NEAR(with_jpeg, draws / 2, draws / 10);
}

TEST(Photometric, RefusesImagesItCannotDegrade) {
  cv::Mat out;
  EXPECT_THROW(ft::apply_photometric_jitter(cv::Mat(), {}, out), cv::Exception);
  EXPECT_THROW(ft::apply_photometric_jitter(cv::Mat(8, 8, CV_8UC3, cv::Scalar::all(9)), {}, out), cv::Exception);
  cv::Mat same(8, 8, CV_8UC1, cv::Scalar(9));
  EXPECT_THROW(ft::apply_photometric_jitter(same, {}, same), cv::Exception);  // no aliasing
}

}  // namespace
