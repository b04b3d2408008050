// The sparse canvas: the row spans the descriptor patches cover, the warp of
// just those pixels (against cv::warpAffine, and each path against a bilinear
// reference up to the image's borders), and orientation planes computed on
// spans only (against the whole-canvas computation).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "landmarks/canvas_warp.h"
#include "landmarks/descriptor.h"

namespace {

struct Corners {
  std::vector<int> x, y;
};

// Corners spread over and around a w x h canvas, a few far outside it.
Corners random_corners(int count, int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> ux(-10, w + 10), uy(-10, h + 10);
  Corners c;
  for (int i = 0; i < count; ++i) {
    c.x.push_back(ux(rng));
    c.y.push_back(uy(rng));
  }
  c.x[0] = -100000;  // a point the canvas never sees
  c.y[1] = 100000;
  return c;
}

cv::Mat covered_pixels(const ft::CanvasSpans& spans, int w, int h) {
  cv::Mat m = cv::Mat::zeros(h, w, CV_8UC1);
  for (int y = 0; y < spans.rows(); ++y)
    for (const ft::Span* s = spans.begin(y); s != spans.end(y); ++s)
      for (int x = s->begin; x < s->end; ++x) m.at<uint8_t>(y, x) += 1;  // counts, to catch overlaps
  return m;
}

cv::Mat smooth_texture(int w, int h, unsigned seed) {
  cv::Mat img(h, w, CV_8UC1);
  cv::theRNG().state = seed;
  cv::randu(img, 0, 256);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 3.0);
  cv::normalize(img, img, 0, 255, cv::NORM_MINMAX);
  return img;
}

ft::Similarity rotation_about(float degrees, float scale, float cx, float cy, float tx, float ty) {
  ft::Similarity t;
  t.a = scale * std::cos(degrees * 3.14159265f / 180.0f);
  t.b = scale * std::sin(degrees * 3.14159265f / 180.0f);
  cv::Point2f c = t.apply({cx, cy});
  t.tx = tx - c.x;
  t.ty = ty - c.y;
  return t;
}

TEST(CanvasSpans, CoverExactlyTheUnionOfThePatchesOnce) {
  const int w = 150, h = 97;  // three 64-pixel words per row, runs crossing word boundaries
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Corners c = random_corners(68, w, h, seed);
    for (const bool whole : {false, true}) {  // clipped to the interior or the whole canvas, odd and even halves
      const int half = 2 * static_cast<int>(seed % 3 + 2) + (whole ? 1 : 0);
      const cv::Rect clip = whole ? cv::Rect(0, 0, w, h) : ft::interior(w, h);
      ft::CanvasSpans spans;
      spans.build(c.x.data(), c.y.data(), 68, half, clip);
      cv::Mat expected = cv::Mat::zeros(h, w, CV_8UC1);
      for (int i = 0; i < 68; ++i) {
        cv::Rect r(c.x[i] - half + 1, c.y[i] - half + 1, 2 * half, 2 * half);
        expected(r & clip).setTo(1);
      }
      cv::Mat got = covered_pixels(spans, w, h);
      EXPECT_EQ(cv::countNonZero(got != expected), 0) << "seed " << seed << " half " << half;
      EXPECT_EQ(spans.pixels(), cv::countNonZero(expected));
      for (int y = 0; y < spans.rows(); ++y)
        for (const ft::Span* s = spans.begin(y); s + 1 < spans.end(y); ++s)
          EXPECT_LT(s->end, (s + 1)->begin) << "spans of row " << y << " touch or are out of order";
    }
  }
}

TEST(CanvasSpans, GrowFromAddsTheFourNeighbours) {
  const int w = 150, h = 97;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Corners c = random_corners(68, w, h, seed);
    ft::CanvasSpans inner, grown;
    inner.build(c.x.data(), c.y.data(), 68, 6, ft::interior(w, h));
    grown.grow_from(inner, w, h);
    cv::Mat expected;
    cv::dilate(covered_pixels(inner, w, h), expected, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
    EXPECT_EQ(grown.rows(), h);
    EXPECT_EQ(cv::countNonZero(covered_pixels(grown, w, h) != expected), 0) << "seed " << seed;
  }
}

TEST(CanvasSpans, RunsEndingOnAWordBoundary) {
  for (const int x0 : {0, 63, 64, 65}) {  // runs starting at, before and after a word boundary
    ft::CanvasSpans spans;
    spans.cover(cv::Rect(x0, 1, 128 - x0, 2));  // every run ends with the last bit of the second word
    ASSERT_EQ(spans.rows(), 3);
    EXPECT_EQ(spans.begin(0), spans.end(0));
    for (int y = 1; y < 3; ++y) {
      ASSERT_EQ(spans.end(y) - spans.begin(y), 1) << "x0 " << x0;
      EXPECT_EQ(spans.begin(y)->begin, x0);
      EXPECT_EQ(spans.begin(y)->end, 128);
    }
  }
}

TEST(CanvasSpans, NoPointsNoSpans) {
  ft::CanvasSpans spans;
  spans.build(nullptr, nullptr, 0, 8, cv::Rect(0, 0, 40, 30));
  EXPECT_EQ(spans.rows(), 30);
  EXPECT_EQ(spans.pixels(), 0);
}

TEST(WarpSpans, MatchesOpenCVBilinearWithReplicatedBorder) {
  cv::Mat image = smooth_texture(120, 90, 7);
  const int w = 100, h = 100;
  // Rotated, scaled and shifted so part of the canvas falls outside the image.
  ft::Similarity canvas_to_image = rotation_about(23.0f, 0.8f, 50.0f, 50.0f, 70.0f, 30.0f);
  ft::CanvasSpans all;
  all.cover(cv::Rect(0, 0, w, h));
  const size_t stride = w + ft::kCanvasPad;
  std::vector<float> canvas(stride * h, 0.0f);
  ft::warp_spans(image, canvas_to_image, all, canvas.data(), stride);
  cv::Mat reference;
  cv::warpAffine(image, reference, canvas_to_image.matrix(), cv::Size(w, h), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  double sum = 0, worst = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double d = std::fabs(canvas[y * stride + x] - reference.at<uint8_t>(y, x));
      sum += d;
      worst = std::max(worst, d);
    }
  // OpenCV rounds weights to 1/32 pixel and the result to an integer.
  EXPECT_LT(sum / (w * h), 0.35);
  EXPECT_LT(worst, 1.5);
}

// Bilinear sample of `image` at (sx, sy), border replicated, in doubles.
double bilinear_reference(const cv::Mat& image, double sx, double sy) {
  sx = std::clamp(sx, 0.0, image.cols - 1.0);
  sy = std::clamp(sy, 0.0, image.rows - 1.0);
  const int ix = std::min(static_cast<int>(sx), image.cols - 2), iy = std::min(static_cast<int>(sy), image.rows - 2);
  const double fx = sx - ix, fy = sy - iy;
  auto at = [&](int y, int x) { return static_cast<double>(image.at<uint8_t>(y, x)); };
  const double top = at(iy, ix) + fx * (at(iy, ix + 1) - at(iy, ix));
  const double bottom = at(iy + 1, ix) + fx * (at(iy + 1, ix + 1) - at(iy + 1, ix));
  return top + fy * (bottom - top);
}

// Every path (the AVX2 loop where the CPU has it; the portable one under
// FT_PORTABLE_LOOPS) against the reference, on an image whose memory ends with
// its last pixel and on a view whose last row ends at its parent's: the canvas
// reaches past all four image borders, so samples sit on the last row and
// column, where the vector loop's reads come closest to the memory's end.
TEST(WarpSpans, EveryPathMatchesBilinearReferenceUpToTheImageBorders) {
  cv::Mat parent = smooth_texture(90, 80, 3);
  const cv::Mat images[] = {smooth_texture(77, 65, 4), parent(cv::Rect(13, 15, 77, 65))};
  Corners c = random_corners(68, 90, 90, 11);
  ft::CanvasSpans spans;
  spans.build(c.x.data(), c.y.data(), 68, 7, cv::Rect(0, 0, 90, 90));
  ft::Similarity t = rotation_about(-31.0f, 0.9f, 45.0f, 45.0f, 40.0f, 30.0f);
  const size_t stride = 90 + ft::kCanvasPad;
  cv::Mat covered = covered_pixels(spans, 90, 90);
  for (const cv::Mat& image : images) {
    ASSERT_EQ(image.ptr<uint8_t>(image.rows - 1) + image.cols, image.dataend);
    std::vector<float> canvas(stride * 90, -1.0f);
    ft::warp_spans(image, t, spans, canvas.data(), stride);
    int on_border = 0;
    for (int y = 0; y < 90; ++y)
      for (int x = 0; x < 90; ++x) {
        if (!covered.at<uint8_t>(y, x)) continue;
        const cv::Point2f s = t.apply(cv::Point2f(static_cast<float>(x), static_cast<float>(y)));
        on_border += s.x >= static_cast<float>(image.cols - 1) || s.y >= static_cast<float>(image.rows - 1);
        ASSERT_NEAR(canvas[y * stride + x], bilinear_reference(image, s.x, s.y), 2e-3) << x << "," << y;
      }
    EXPECT_GT(on_border, 100);
  }
}

TEST(WarpSpans, NonFiniteTransformGivesFiniteSamples) {
  cv::Mat image = smooth_texture(40, 40, 5);
  ft::Similarity t;
  t.a = std::numeric_limits<float>::quiet_NaN();
  t.tx = std::numeric_limits<float>::infinity();
  ft::CanvasSpans all;
  all.cover(cv::Rect(0, 0, 30, 30));
  const size_t stride = 30 + ft::kCanvasPad;
  std::vector<float> canvas(stride * 30, 0.0f);
  ft::warp_spans(image, t, all, canvas.data(), stride);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x) ASSERT_TRUE(std::isfinite(canvas[y * stride + x]));
}

TEST(OrientationPlanes, SpansOnlyMatchTheWholeCanvasInsideTheSpans) {
  const int w = 110, h = 96;
  cv::Mat canvas8 = smooth_texture(w, h, 9);
  const size_t stride = w + ft::kCanvasPad;
  std::vector<float> canvas(stride * h, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) canvas[y * stride + x] = canvas8.at<uint8_t>(y, x);
  Corners c = random_corners(68, w, h, 4);
  ft::CanvasSpans described;
  described.build(c.x.data(), c.y.data(), 68, 8, ft::interior(w, h));
  ft::OrientationPlanes sparse, whole;
  sparse.compute(canvas.data(), stride, w, h, described);
  whole.compute(canvas8);
  cv::Mat covered = covered_pixels(described, w, h);
  int compared = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!covered.at<uint8_t>(y, x)) continue;
      for (int o = 0; o < ft::kOrientationBins; ++o)
        ASSERT_EQ(sparse.pixel(x, y)[o], whole.pixel(x, y)[o]) << x << "," << y << " bin " << o;
      ++compared;
    }
  EXPECT_GT(compared, w * h / 4);
  // And so the descriptors of those patches are the same.
  std::vector<float> ds(ft::kDescriptorSize), dw(ft::kDescriptorSize);
  for (int i = 2; i < 68; ++i) {
    ft::describe_point(sparse, c.x[i], c.y[i], 4, ds.data());
    ft::describe_point(whole, c.x[i], c.y[i], 4, dw.data());
    for (int k = 0; k < ft::kDescriptorSize; ++k) ASSERT_EQ(ds[k], dw[k]) << "point " << i;
  }
}

}  // namespace
