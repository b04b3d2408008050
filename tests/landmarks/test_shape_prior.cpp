// ShapePrior: what it keeps and what it removes, its invariance to where the
// face sits in the image, and its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "landmarks/pts_io.h"
#include "landmarks/shape_prior.h"

namespace {

constexpr int kDims = 2 * ft::kShapePoints;

// A base face-like layout and two fixed directions of variation.
struct Population {
  ft::Shape base;
  Eigen::VectorXf mode_a, mode_b;
  Population() : mode_a(kDims), mode_b(kDims) {
    for (int i = 0; i < ft::kShapePoints; ++i) {
      const float t = 2.0f * static_cast<float>(M_PI) * static_cast<float>(i) / ft::kShapePoints;
      base[i] = {60.0f * std::cos(t), 70.0f * std::sin(t)};
      mode_a[2 * i] = std::cos(2 * t);
      mode_a[2 * i + 1] = 0.0f;
      mode_b[2 * i] = 0.0f;
      mode_b[2 * i + 1] = std::sin(3 * t);
    }
  }
  // base + a * mode_a + b * mode_b, then a similarity (scale, angle, shift).
  ft::Shape make(float a, float b, float scale, float angle, cv::Point2f shift) const {
    ft::Shape s = base;
    ft::as_vector(s) += a * mode_a + b * mode_b;
    ft::Similarity t;
    t.a = scale * std::cos(angle);
    t.b = scale * std::sin(angle);
    t.tx = shift.x;
    t.ty = shift.y;
    return ft::transform(t, s);
  }
};

ft::ShapePrior fitted(const Population& pop, float noise_iod) {
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<ft::Shape> shapes;
  for (int k = 0; k < 400; ++k)
    shapes.push_back(pop.make(8.0f * g(rng), 5.0f * g(rng), 1.0f + 0.3f * u(rng), 0.2f * u(rng),
                              {100.0f * u(rng), 100.0f * u(rng)}));
  return ft::ShapePrior::fit(shapes, noise_iod);
}

float max_distance(const ft::Shape& a, const ft::Shape& b) {
  float d = 0.0f;
  for (int i = 0; i < ft::kShapePoints; ++i) d = std::max(d, static_cast<float>(cv::norm(a[i] - b[i])));
  return d;
}

TEST(ShapePrior, AnEmptyPriorChangesNothing) {
  Population pop;
  ft::Shape s = pop.make(3, -2, 1.5f, 0.3f, {10, 20});
  EXPECT_EQ(max_distance(ft::ShapePrior().apply(s), s), 0.0f);
}

TEST(ShapePrior, KeepsTheShapesFacesTakeAndRemovesWhatTheyNeverDo) {
  Population pop;
  ft::ShapePrior prior = fitted(pop, 0.002f);
  ASSERT_EQ(prior.shrink().size(), kDims);
  // Two directions vary, and the alignment of an elliptic base to differently
  // scaled copies of it adds a third: their shrink factors are near 1, the
  // rest near 0.
  EXPECT_GT(prior.shrink()[2], 0.99f);
  EXPECT_LT(prior.shrink()[3], 1e-3f);
  const ft::Shape face = pop.make(6, -4, 2.0f, -0.15f, {300, 200});
  EXPECT_LT(max_distance(prior.apply(face), face), 0.05f);  // within 0.05 px of a ~250 px face
  // A jitter of the points in no face-like direction: mostly removed.
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0.0f, 1.5f);
  ft::Shape noisy = face;
  for (auto& p : noisy) p += cv::Point2f(g(rng), g(rng));
  double before = 0, after = 0;
  const ft::Shape cleaned = prior.apply(noisy);
  for (int i = 0; i < ft::kShapePoints; ++i) {
    before += cv::norm(noisy[i] - face[i]);
    after += cv::norm(cleaned[i] - face[i]);
  }
  EXPECT_LT(after, 0.25 * before);
}

TEST(ShapePrior, StrongerNoiseShrinksMore) {
  Population pop;
  ft::ShapePrior weak = fitted(pop, 0.002f), strong = fitted(pop, 0.2f);
  EXPECT_LT(strong.shrink()[0], weak.shrink()[0]);
  const ft::Shape face = pop.make(12, 8, 1.0f, 0.0f, {0, 0});
  // Shrinking pulls a shape towards the mean: a large deviation comes back part way.
  ft::Shape mean_face = pop.make(0, 0, 1.0f, 0.0f, {0, 0});
  EXPECT_LT(max_distance(strong.apply(face), mean_face), max_distance(face, mean_face));
  EXPECT_GT(max_distance(strong.apply(face), face), max_distance(weak.apply(face), face));
}

TEST(ShapePrior, MovesWithTheFace) {
  // Applying the prior and then a similarity is the same as the reverse.
  Population pop;
  ft::ShapePrior prior = fitted(pop, 0.05f);
  std::mt19937 rng(9);
  std::normal_distribution<float> g(0.0f, 2.0f);
  ft::Shape s = pop.make(4, 3, 1.0f, 0.0f, {0, 0});
  for (auto& p : s) p += cv::Point2f(g(rng), g(rng));
  ft::Similarity t;
  t.a = 1.7f * std::cos(0.4f);
  t.b = 1.7f * std::sin(0.4f);
  t.tx = 250;
  t.ty = -40;
  EXPECT_LT(max_distance(prior.apply(ft::transform(t, s)), ft::transform(t, prior.apply(s))), 1e-2f);
}

TEST(ShapePrior, LeavesShapesItCannotAlignAlone) {
  Population pop;
  ft::ShapePrior prior = fitted(pop, 0.02f);
  ft::Shape collapsed;
  collapsed.fill({5.0f, 5.0f});
  EXPECT_EQ(max_distance(prior.apply(collapsed), collapsed), 0.0f);
  ft::Shape bad = pop.base;
  bad[7].x = NAN;
  const ft::Shape out = prior.apply(bad);
  EXPECT_TRUE(std::isnan(out[7].x));
  EXPECT_EQ(out[8], bad[8]);
}

TEST(ShapePrior, ShutEyeCopiesCloseTheLidsAndNothingElse) {
  Population pop;
  std::vector<ft::Shape> shapes = {pop.make(1, 0, 1, 0, {0, 0}), pop.make(0, 1, 1, 0, {0, 0})};
  std::vector<ft::Shape> out = ft::with_shut_eye_copies(shapes);
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(max_distance(out[0], shapes[0]), 0.0f);  // the originals first, unchanged
  EXPECT_EQ(max_distance(out[1], shapes[1]), 0.0f);
  const int left[][2] = {{43, 47}, {44, 46}}, right[][2] = {{37, 41}, {38, 40}};
  auto shut = [](const ft::Shape& s, const int (&lids)[2][2]) {
    for (const auto& p : lids)
      if (s[p[0]] != s[p[1]]) return false;
    return true;
  };
  EXPECT_TRUE(shut(out[2], left) && shut(out[2], right));    // face 0: both
  EXPECT_TRUE(shut(out[3], right) && !shut(out[3], left));   // face 0 (even): the right eye
  EXPECT_TRUE(shut(out[4], left) && shut(out[4], right));    // face 1: both
  EXPECT_TRUE(shut(out[5], left) && !shut(out[5], right));   // face 1 (odd): the left eye
  // A quarter of the way from the lower lid to the upper; no other point moves.
  const cv::Point2f expected = shapes[0][41] + 0.25f * (shapes[0][37] - shapes[0][41]);
  EXPECT_LT(cv::norm(out[2][37] - expected), 1e-4);
  for (int i = 0; i < ft::kShapePoints; ++i) {
    if (i < 37 || i > 47 || i == 39 || i == 42 || i == 45) {
      EXPECT_EQ(out[2][i], shapes[0][i]) << i;
    }
  }
}

// eye_aspect (shape.h): the lid gap over the eye's width, what the trainer's
// shut-eye starts and the bench scripts call an eye shut; the same under a
// similarity, 0 for the shut copies' eyes and for coincident corners.
TEST(ShapePrior, EyeAspectIsTheLidGapOverTheEyeWidth) {
  const ft::Shape face = ft::read_pts(std::string(FT_TEST_DATA_DIR) + "/lfpw_image_0001.pts");
  for (const auto& eye : ft::kEyes) {
    const float a = ft::eye_aspect(face, eye);
    EXPECT_GT(a, 0.2f);  // the test face's eyes are open
    EXPECT_LT(a, 0.5f);
    float gap = 0.0f;
    for (const auto& pair : eye.lids) gap += static_cast<float>(cv::norm(face[pair[0]] - face[pair[1]]));
    EXPECT_NEAR(a, 0.5f * gap / static_cast<float>(cv::norm(face[eye.corners[0]] - face[eye.corners[1]])), 1e-6f);
    ft::Similarity t;
    t.a = 1.7f * std::cos(0.4f);
    t.b = 1.7f * std::sin(0.4f);
    t.tx = -30.0f;
    t.ty = 12.0f;
    EXPECT_NEAR(ft::eye_aspect(ft::transform(t, face), eye), a, 1e-4f);
  }
  const std::vector<ft::Shape> copies = ft::with_shut_eye_copies({face});
  EXPECT_EQ(ft::eye_aspect(copies[1], ft::kEyes[0]), 0.0f);  // both shut
  EXPECT_EQ(ft::eye_aspect(copies[1], ft::kEyes[1]), 0.0f);
  EXPECT_EQ(ft::eye_aspect(copies[2], ft::kEyes[0]), 0.0f);  // face 0 (even): points 36-41 shut
  EXPECT_EQ(ft::eye_aspect(copies[2], ft::kEyes[1]), ft::eye_aspect(face, ft::kEyes[1]));
  ft::Shape collapsed = face;
  collapsed[39] = collapsed[36];
  EXPECT_EQ(ft::eye_aspect(collapsed, ft::kEyes[0]), 0.0f);
}

TEST(ShapePrior, RefusesWhatItCannotFitOrHold) {
  Population pop;
  auto status = [](auto f) {
    try {
      f();
    } catch (const ft::Error& e) {
      return e.status();
    }
    return ft::Status::kOk;
  };
  EXPECT_EQ(status([&] { ft::ShapePrior::fit({pop.base}, 0.02f); }), ft::Status::kInvalidArgument);
  EXPECT_EQ(status([&] { ft::ShapePrior::fit({pop.base, pop.make(1, 1, 1, 0, {0, 0})}, 0.0f); }), ft::Status::kInvalidArgument);
  ft::ShapePrior p = fitted(pop, 0.02f);
  EXPECT_EQ(status([&] { ft::ShapePrior::from_parts(p.mean().head(10), p.modes(), p.shrink()); }), ft::Status::kBadModel);
  EXPECT_EQ(status([&] { ft::ShapePrior::from_parts(p.mean(), p.modes().topRows(5), p.shrink()); }), ft::Status::kBadModel);
  Eigen::VectorXf negative = p.shrink();
  negative[0] = -0.1f;
  EXPECT_EQ(status([&] { ft::ShapePrior::from_parts(p.mean(), p.modes(), negative); }), ft::Status::kBadModel);
  EXPECT_EQ(status([&] { ft::ShapePrior::from_parts(p.mean(), p.modes(), p.shrink()); }), ft::Status::kOk);
}

}  // namespace
