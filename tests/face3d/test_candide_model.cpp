// The Candide-3 loader on the shipped model and on broken copies of it, and
// the 68-point correspondence against the mesh's own geometry.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/error.h"
#include "face3d/candide_model.h"
#include "face3d/correspondence.h"
#include "face3d/face_basis.h"

namespace {

const std::string kModelPath = std::string(FT_SOURCE_DIR) + "/models/candide3.wfm";

std::string model_text() {
  std::ifstream in(kModelPath, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

void expect_bad_model(const std::string& text, const std::string& needle) {
  try {
    ft::parse_candide3(text, "broken.wfm");
    FAIL() << "accepted a broken model, expected a message with: " << needle;
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kBadModel);
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(CandideModel, LoadsTheShippedModel) {
  ft::CandideModel m = ft::load_candide3(kModelPath);
  EXPECT_EQ(m.version, "Candide-3.1.6");
  EXPECT_EQ(m.vertex_count(), 113);
  EXPECT_EQ(m.faces.size(), 184u);
  EXPECT_EQ(m.animation_units.size(), 65u);
  EXPECT_EQ(m.shape_units.size(), 14u);
  EXPECT_EQ(m.animation_unit("AUV11").name, "AUV11 Jaw drop (AU26/27)");
  EXPECT_EQ(m.animation_unit("AUV11").displacements.size(), 12u);
  EXPECT_EQ(m.shape_units.back().name, "Chin width");
  EXPECT_DOUBLE_EQ(m.vertices(1, 10), -0.852);  // chin
}

TEST(CandideModel, MissingFileIsAnIoError) {
  try {
    ft::load_candide3("no/such/dir/candide3.wfm");
    FAIL();
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kIo);
  }
}

TEST(CandideModel, RefusesMalformedFilesNamingLineAndSection) {
  const std::string good = model_text();
  expect_bad_model(replace_once(good, "# Candide-3.1.6", "# something else"), "first line");
  expect_bad_model(replace_once(good, "0.000000    1.061000    -0.371000", "0.0 abc -0.371"), "line 40 (VERTEX LIST)");
  expect_bad_model(replace_once(good, "0.000000    1.061000    -0.371000", "0.0 1.0"), "expected 3 coordinates");
  expect_bad_model(replace_once(good, "0   11  1\n", "0   11  113\n"), "(FACE LIST): vertex index 113");
  expect_bad_model(replace_once(good, "# FACE LIST:", "# FACES:"), "FACE LIST");
  expect_bad_model(replace_once(good, "10   0.000000   -0.130000   -0.150000", "10 0 nan 0"), "ANIMATION UNITS LIST");
  expect_bad_model(good.substr(0, good.find("# SHAPE UNITS LIST:") + 30), "SHAPE UNITS LIST");
  expect_bad_model(good.substr(0, 3000), "VERTEX LIST");
}

TEST(FaceBasis, RefusesAModelThatIsNotCandide3) {
  std::string text = "# Candide-3 tiny\n# VERTEX LIST:\n3\n0 0 0\n1 0 0\n0 1 0\n# FACE LIST:\n1\n0 1 2\n"
                     "# ANIMATION UNITS LIST:\n0\n# SHAPE UNITS LIST:\n0\n";
  ft::CandideModel m = ft::parse_candide3(text, "tiny.wfm");
  EXPECT_EQ(m.vertex_count(), 3);
  try {
    ft::FaceBasis basis(m);
    FAIL();
  } catch (const ft::Error& e) {
    EXPECT_EQ(e.status(), ft::Status::kBadModel);
  }
}

TEST(Correspondence, LandmarksSitWhereTheMarkupSays) {
  // The correspondence table itself: Candide-3's own positions, not the learned ones.
  ft::FaceBasis basis(ft::load_candide3(kModelPath), Eigen::Matrix3Xd(3, 0));
  Eigen::VectorXd s = Eigen::VectorXd::Zero(basis.shape_count()), a = Eigen::VectorXd::Zero(basis.animation_count());
  Eigen::Matrix3Xd lm = basis.landmarks(s, a);
  // iBUG runs from the subject's right (-X) to the left (+X) along the jaw.
  for (int i = 0; i < 8; ++i) EXPECT_LT(lm(0, i), lm(0, i + 1)) << i;
  EXPECT_NEAR(lm(0, 8), 0.0, 1e-12);  // chin on the midline
  // Mirror symmetry of the markup: jaw i <-> 16 - i, eyes 36 <-> 45, mouth 48 <-> 54.
  const int pairs[][2] = {{0, 16}, {3, 13}, {17, 26}, {19, 24}, {31, 35}, {36, 45}, {37, 44}, {41, 46},
                          {39, 42}, {48, 54}, {49, 53}, {59, 55}, {60, 64}, {61, 63}, {67, 65}};
  for (const auto& p : pairs) {
    EXPECT_NEAR(lm(0, p[0]), -lm(0, p[1]), 1e-9) << p[0] << " " << p[1];
    EXPECT_NEAR(lm(1, p[0]), lm(1, p[1]), 1e-9) << p[0] << " " << p[1];
  }
  // Vertical order: brows above eyes above nose tip above mouth above chin.
  EXPECT_GT(lm(1, 19), lm(1, 37));
  EXPECT_GT(lm(1, 37), lm(1, 41));
  EXPECT_GT(lm(1, 41), lm(1, 30));
  EXPECT_GT(lm(1, 30), lm(1, 51));
  EXPECT_GT(lm(1, 57), lm(1, 8));
  // The nose tip is the most forward landmark.
  for (int i = 0; i < ft::kLandmarkCount; ++i)
    if (i != 30) {
      EXPECT_LT(lm(2, i), lm(2, 30)) << i;
    }
}

TEST(FaceBasis, EyeClosureUnitsCloseEachEyeLikeHalfOfAuv6) {
  ft::FaceBasis basis(ft::load_candide3(kModelPath));
  Eigen::VectorXd s = Eigen::VectorXd::Zero(basis.shape_count()), a = Eigen::VectorXd::Zero(basis.animation_count());
  a[ft::kAnimLeftEyeClosed] = 1.0;
  Eigen::Matrix3Xd lm = basis.landmarks(s, a);
  EXPECT_NEAR(lm(1, 43), lm(1, 47), 0.01);  // left lids meet
  EXPECT_NEAR(lm(1, 44), lm(1, 46), 0.01);
  EXPECT_GT(lm(1, 37) - lm(1, 41), 0.05);  // the right eye stays open
  EXPECT_NE(basis.animation_names()[ft::kAnimJawDrop].find("Jaw drop"), std::string::npos);
}

// The lids' net closure: the closure unit alone reads as itself, a raiser that
// puts the lids back where they were cancels it, and nothing else is needed to
// read it (independent of the person's shape).
TEST(FaceBasis, LidClosureWeightsMeasureTheNetClosureOfEachEye) {
  ft::FaceBasis basis(ft::load_candide3(kModelPath));
  const Eigen::RowVectorXd& left = basis.lid_closure_weights(0);
  const Eigen::RowVectorXd& right = basis.lid_closure_weights(1);
  EXPECT_DOUBLE_EQ(left[ft::kAnimLeftEyeClosed], 1.0);
  EXPECT_DOUBLE_EQ(right[ft::kAnimRightEyeClosed], 1.0);
  EXPECT_NEAR(left[ft::kAnimRightEyeClosed], 0.0, 1e-12);  // one eye's closure leaves the other
  EXPECT_NEAR(right[ft::kAnimLeftEyeClosed], 0.0, 1e-12);
  EXPECT_LT(left[ft::kAnimUpperLidRaiser], 0.0);  // the raiser opens the lids
  EXPECT_LT(right[ft::kAnimUpperLidRaiser], 0.0);

  // Closure 0.9 with the raiser that restores the gap: the lids are open, and
  // the mean vertical gap of the lid pairs is the neutral one.
  Eigen::VectorXd s = Eigen::VectorXd::Zero(basis.shape_count()), a = Eigen::VectorXd::Zero(basis.animation_count());
  auto gap = [&](const Eigen::VectorXd& units) {
    Eigen::Matrix3Xd lm = basis.landmarks(s, units);
    return 0.5 * ((lm(1, 43) - lm(1, 47)) + (lm(1, 44) - lm(1, 46)));
  };
  const double neutral = gap(a);
  a[ft::kAnimLeftEyeClosed] = 0.9;
  a[ft::kAnimUpperLidRaiser] = -0.9 / left[ft::kAnimUpperLidRaiser];
  EXPECT_NEAR(left.dot(a), 0.0, 1e-12);
  EXPECT_NEAR(gap(a), neutral, 1e-9);
  // Half the gap closed, whatever the shape units say.
  a.setZero();
  a[ft::kAnimLeftEyeClosed] = 0.5;
  for (int k = 0; k < basis.shape_count(); ++k) s[k] = 0.4 * ((k % 3) - 1);
  const Eigen::VectorXd none = Eigen::VectorXd::Zero(basis.animation_count());
  Eigen::VectorXd shut = none;
  shut[ft::kAnimLeftEyeClosed] = 1.0;
  EXPECT_NEAR((gap(none) - gap(a)) / (gap(none) - gap(shut)), left.dot(a), 1e-9);
}

}  // namespace
