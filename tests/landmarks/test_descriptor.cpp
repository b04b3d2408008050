// The fast descriptor (orientation planes + separable trilinear binning) against
// a slow, literal implementation of the same definition on a few patches.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/core.hpp>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "landmarks/descriptor.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Literal definition: every patch pixel, std::atan2, the 2D Gaussian, the tent
// weight of every one of the 16 cells, the linear split between two bins.
std::vector<float> slow_descriptor(const cv::Mat& canvas, int corner_x, int corner_y, int cell,
                                   ft::DescriptorNorm norm) {
  std::vector<double> hist(ft::kDescriptorSize, 0.0);
  const double c = cell, sigma = 2.0 * c;
  for (int py = corner_y + 1 - 2 * cell; py <= corner_y + 2 * cell; ++py) {
    for (int px = corner_x + 1 - 2 * cell; px <= corner_x + 2 * cell; ++px) {
      if (px < 1 || py < 1 || px > canvas.cols - 2 || py > canvas.rows - 2) continue;
      double gx = double(canvas.at<uint8_t>(py, px + 1)) - canvas.at<uint8_t>(py, px - 1);
      double gy = double(canvas.at<uint8_t>(py + 1, px)) - canvas.at<uint8_t>(py - 1, px);
      double mag = std::sqrt(gx * gx + gy * gy);
      double angle = std::atan2(gy, gx);
      if (angle < 0) angle += 2 * kPi;
      double bin = angle / (2 * kPi) * ft::kOrientationBins;
      int b0 = static_cast<int>(std::floor(bin));
      double fb = bin - b0;
      double u = px - (corner_x + 0.5), v = py - (corner_y + 0.5);
      double g = std::exp(-(u * u + v * v) / (2 * sigma * sigma));
      for (int cy = 0; cy < 4; ++cy) {
        for (int cx = 0; cx < 4; ++cx) {
          double wx = std::max(0.0, 1.0 - std::fabs(u / c + 1.5 - cx));
          double wy = std::max(0.0, 1.0 - std::fabs(v / c + 1.5 - cy));
          double w = g * wx * wy * mag;
          hist[(cy * 4 + cx) * 8 + (b0 % 8)] += w * (1 - fb);
          hist[(cy * 4 + cx) * 8 + ((b0 + 1) % 8)] += w * fb;
        }
      }
    }
  }
  auto normalise = [&] {
    double s = 0;
    for (double h : hist) s += h * h;
    if (s < 1e-12) return;
    for (double& h : hist) h /= std::sqrt(s);
  };
  normalise();
  for (double& h : hist) h = std::min(h, double(ft::kDescriptorClip));
  normalise();
  if (norm == ft::DescriptorNorm::kRootSift) {
    for (double& h : hist) h = std::sqrt(h);
    normalise();
  }
  return std::vector<float>(hist.begin(), hist.end());
}

cv::Mat textured_canvas(int w, int h, unsigned seed) {
  cv::Mat img(h, w, CV_8UC1, cv::Scalar(60));
  cv::circle(img, cv::Point(w / 2, h / 2), w / 5, cv::Scalar(200), -1);  // a strong edge, all orientations
  cv::Mat noise(h, w, CV_8UC1);
  cv::theRNG().state = seed;
  cv::randu(noise, 0, 50);
  img += noise;
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.2);
  return img;
}

void expect_matches_reference(const cv::Mat& canvas, int x, int y, int cell,
                              ft::DescriptorNorm norm = ft::DescriptorNorm::kSift) {
  ft::OrientationPlanes planes;
  planes.compute(canvas);
  std::vector<float> fast(ft::kDescriptorSize);
  ft::describe_point(planes, x, y, cell, fast.data(), norm);
  std::vector<float> slow = slow_descriptor(canvas, x, y, cell, norm);
  // RootSIFT values are compared squared: the square root is steep near zero, so
  // a 1e-8 bin (the fast angle's 2e-4 rad error leaking into a neighbour bin)
  // would differ by 1e-4 from an exact zero.
  const bool root = norm == ft::DescriptorNorm::kRootSift;
  double squares = 0;
  for (int i = 0; i < ft::kDescriptorSize; ++i) {
    EXPECT_NEAR(root ? fast[i] * fast[i] : fast[i], root ? slow[i] * slow[i] : slow[i], 2e-4)
        << "value " << i << " at corner " << x << "," << y << " cell " << cell;
    squares += fast[i] * fast[i];
  }
  EXPECT_NEAR(squares, 1.0, 1e-3);
}

TEST(Descriptor, MatchesSlowReferenceInside) {
  cv::Mat canvas = textured_canvas(96, 80, 1);
  expect_matches_reference(canvas, 40, 38, 4);
  expect_matches_reference(canvas, 47, 40, 6);
  expect_matches_reference(canvas, 30, 50, 3);
  expect_matches_reference(canvas, 60, 30, 5);
}

TEST(Descriptor, MatchesSlowReferenceAcrossTheBorder) {
  cv::Mat canvas = textured_canvas(64, 64, 2);
  expect_matches_reference(canvas, 2, 3, 4);    // patch mostly left of and above the canvas
  expect_matches_reference(canvas, 61, 60, 5);  // patch mostly right of and below it
}

TEST(Descriptor, RootSiftMatchesSlowReference) {
  cv::Mat canvas = textured_canvas(96, 80, 3);
  const auto root = ft::DescriptorNorm::kRootSift;
  expect_matches_reference(canvas, 40, 38, 4, root);
  expect_matches_reference(canvas, 30, 50, 3, root);
  expect_matches_reference(canvas, 2, 3, 4, root);
}

TEST(Descriptor, RootSiftIsTheRootOfTheSiftDescriptor) {
  // Same patch, both normalisations: the second is the square root of the
  // first, rescaled to unit length (so it is no copy of the first either).
  cv::Mat canvas = textured_canvas(96, 80, 4);
  ft::OrientationPlanes planes;
  planes.compute(canvas);
  std::vector<float> sift(ft::kDescriptorSize), root(ft::kDescriptorSize);
  ft::describe_point(planes, 44, 40, 4, sift.data(), ft::DescriptorNorm::kSift);
  ft::describe_point(planes, 44, 40, 4, root.data(), ft::DescriptorNorm::kRootSift);
  double sum = 0, largest_change = 0;
  for (float v : sift) sum += v;
  for (int i = 0; i < ft::kDescriptorSize; ++i) {
    EXPECT_NEAR(root[i], std::sqrt(sift[i] / sum), 1e-5) << "value " << i;
    largest_change = std::max(largest_change, std::fabs(double(root[i]) - sift[i]));
  }
  EXPECT_GT(largest_change, 0.01);
}

TEST(Descriptor, FlatPatchGivesZerosNotNaN) {
  cv::Mat flat(64, 64, CV_8UC1, cv::Scalar(77));
  ft::OrientationPlanes planes;
  planes.compute(flat);
  for (auto norm : {ft::DescriptorNorm::kSift, ft::DescriptorNorm::kRootSift}) {
    std::vector<float> d(ft::kDescriptorSize, -1.0f);
    ft::describe_point(planes, 30, 30, 4, d.data(), norm);
    for (float v : d) EXPECT_EQ(v, 0.0f);
    ft::describe_point(planes, -500, 900, 4, d.data(), norm);  // entirely outside the canvas
    for (float v : d) EXPECT_EQ(v, 0.0f);
  }
}

TEST(Descriptor, FastAngleAgreesWithAtan2) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-255.0f, 255.0f);
  for (int i = 0; i < 20000; ++i) {
    float y = u(rng), x = u(rng);
    double ref = std::atan2(y, x);
    if (ref < 0) ref += 2 * kPi;
    double got = ft::fast_angle(y, x);
    double diff = std::fabs(got - ref);
    diff = std::min(diff, 2 * kPi - diff);
    ASSERT_LT(diff, 3e-4) << x << "," << y;
    ASSERT_GE(got, 0.0);
    ASSERT_LT(got, 2 * kPi);
  }
}

TEST(Descriptor, RotatingTheCanvasShiftsTheOrientationBins) {
  // A vertical edge has its gradient along +x (bin 0); rotated by 90 degrees
  // (clockwise on screen, y down) the gradient points along +y: bin 2.
  cv::Mat edge(64, 64, CV_8UC1, cv::Scalar(20));
  edge(cv::Rect(32, 0, 32, 64)).setTo(220);
  cv::Mat rotated;
  cv::rotate(edge, rotated, cv::ROTATE_90_CLOCKWISE);
  ft::OrientationPlanes a, b;
  a.compute(edge);
  b.compute(rotated);
  std::vector<float> da(ft::kDescriptorSize), db(ft::kDescriptorSize);
  ft::describe_point(a, 31, 31, 4, da.data());
  ft::describe_point(b, 31, 31, 4, db.data());
  double bin0 = 0, bin2 = 0;
  for (int cell = 0; cell < 16; ++cell) {
    bin0 += da[cell * 8 + 0];
    bin2 += db[cell * 8 + 2];
  }
  EXPECT_GT(bin0, 0.5);
  EXPECT_GT(bin2, 0.5);
}

}  // namespace
