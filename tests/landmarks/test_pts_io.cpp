// 300-W .pts parsing: the format, 1-based coordinates, and clear refusals.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "common/error.h"
#include "landmarks/pts_io.h"

namespace {

std::string pts_text(int declared, int written) {
  std::string s = "version: 1\nn_points:  " + std::to_string(declared) + "\n{\n";
  for (int i = 0; i < written; ++i) s += std::to_string(10 + i) + ".5 " + std::to_string(200 - i) + ".25\n";
  return s + "}\n";
}

template <typename Fn>
std::string error_of(Fn fn) {
  try {
    fn();
  } catch (const ft::Error& e) {
    EXPECT_NE(e.status(), ft::Status::kOk);
    return e.what();
  }
  ADD_FAILURE() << "no error thrown";
  return {};
}

TEST(PtsIo, ParsesAndConvertsToZeroBased) {
  ft::Shape s = ft::parse_pts(pts_text(68, 68), "x.pts");
  EXPECT_FLOAT_EQ(s[0].x, 9.5f);
  EXPECT_FLOAT_EQ(s[0].y, 199.25f);
  EXPECT_FLOAT_EQ(s[67].x, 76.5f);
}

TEST(PtsIo, RefusesWrongPointCount) {
  EXPECT_NE(error_of([] { ft::parse_pts(pts_text(49, 49), "a.pts"); }).find("n_points = 49"), std::string::npos);
  EXPECT_NE(error_of([] { ft::parse_pts(pts_text(68, 60), "b.pts"); }).find("only 60 of 68"), std::string::npos);
  EXPECT_NE(error_of([] { ft::parse_pts(pts_text(68, 70), "c.pts"); }).find("more than 68"), std::string::npos);
}

TEST(PtsIo, RefusesMalformedNumbersAndHeaders) {
  std::string bad = pts_text(68, 68);
  bad.replace(bad.find("10.5"), 4, "1O.5");
  EXPECT_NE(error_of([&] { ft::parse_pts(bad, "d.pts"); }).find("point 1"), std::string::npos);
  EXPECT_NE(error_of([] { ft::parse_pts("version: 1\nn_points: 68\n", "e.pts"); }).find("'{'"), std::string::npos);
  EXPECT_NE(error_of([] { ft::read_pts("/nonexistent/dir/f.pts"); }).find("cannot open"), std::string::npos);
}

TEST(PtsIo, WriteThenReadRoundTrips) {
  ft::Shape s = ft::parse_pts(pts_text(68, 68), "x.pts");
  std::string path = (std::filesystem::temp_directory_path() / "ft_test_roundtrip.pts").string();
  ft::write_pts(path, s);
  ft::Shape back = ft::read_pts(path);
  for (int i = 0; i < ft::kShapePoints; ++i) {
    EXPECT_NEAR(back[i].x, s[i].x, 1e-3);
    EXPECT_NEAR(back[i].y, s[i].y, 1e-3);
  }
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  std::filesystem::remove(path);
}

TEST(Shape, MirrorMapIsAnInvolutionAndMirrorsTwiceToIdentity) {
  const auto& m = ft::mirror_index();
  for (int i = 0; i < ft::kShapePoints; ++i) EXPECT_EQ(m[m[i]], i);
  EXPECT_EQ(m[36], 45);
  EXPECT_EQ(m[48], 54);
  EXPECT_EQ(m[30], 30);
  ft::Shape s = ft::parse_pts(pts_text(68, 68), "x.pts");
  ft::Shape back = ft::mirror_shape(ft::mirror_shape(s, 300), 300);
  for (int i = 0; i < ft::kShapePoints; ++i) EXPECT_FLOAT_EQ(back[i].x, s[i].x);
}

TEST(Shape, SimilarityEstimateRecoversAKnownTransform) {
  ft::Shape s = ft::parse_pts(pts_text(68, 68), "x.pts");
  for (int i = 0; i < ft::kShapePoints; ++i) s[i].y += static_cast<float>((i * 37) % 11);  // not collinear
  ft::Similarity t;
  t.a = 1.3f * std::cos(0.4f);
  t.b = 1.3f * std::sin(0.4f);
  t.tx = -20.0f;
  t.ty = 7.5f;
  ft::Similarity e = ft::estimate_similarity(s, ft::transform(t, s));
  EXPECT_NEAR(e.a, t.a, 1e-4);
  EXPECT_NEAR(e.b, t.b, 1e-4);
  EXPECT_NEAR(e.tx, t.tx, 1e-2);
  EXPECT_NEAR(e.ty, t.ty, 1e-2);
  ft::Shape back = ft::transform(e.inverse(), ft::transform(t, s));
  for (int i = 0; i < ft::kShapePoints; ++i) EXPECT_NEAR(back[i].x, s[i].x, 1e-2);
}

}  // namespace
