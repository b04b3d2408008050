// The measurement model: rotation conventions of facetrack.h and the analytic
// Jacobian (eq. 18-20) against central differences, block by block.
#include <gtest/gtest.h>

#include <cmath>

#include "face3d/face_basis.h"
#include "kernel/projection.h"
#include "kernel/rotation.h"

namespace {

const std::string kModelPath = std::string(FT_SOURCE_DIR) + "/models/candide3.wfm";
constexpr double kDeg = M_PI / 180.0;

TEST(Rotation, FollowsTheHeaderConventions) {
  // Facing the camera: head X -> image right, head Y -> image up, nose toward the camera.
  Eigen::Matrix3d r = ft::head_rotation(Eigen::Vector3d::Zero());
  EXPECT_TRUE(r.isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()));
  Eigen::Vector3d nose(0, 0, 1), top(0, 1, 0);
  EXPECT_GT((ft::head_rotation({20 * kDeg, 0, 0}) * nose).x(), 0.1);   // yaw > 0: nose to image right
  EXPECT_LT((ft::head_rotation({0, 20 * kDeg, 0}) * nose).y(), -0.1);  // pitch > 0: nose up (image y down)
  EXPECT_LT((ft::head_rotation({0, 0, 20 * kDeg}) * top).x(), -0.1);   // roll > 0: top of head to image left
}

TEST(Rotation, EulerRoundTripAndDerivatives) {
  for (Eigen::Vector3d ypr : {Eigen::Vector3d(0.3, -0.2, 0.5), Eigen::Vector3d(-0.6, 0.4, -0.1),
                              Eigen::Vector3d(0, 0, 0)}) {
    EXPECT_TRUE(ft::yaw_pitch_roll_from(ft::head_rotation(ypr)).isApprox(ypr, 1e-12) || ypr.isZero());
    auto d = ft::head_rotation_derivatives(ypr);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[k] = 1e-6;
      Eigen::Matrix3d numeric = (ft::head_rotation(ypr + e) - ft::head_rotation(ypr - e)) / 2e-6;
      EXPECT_LT((numeric - d[static_cast<size_t>(k)]).cwiseAbs().maxCoeff(), 1e-8) << k;
    }
  }
}

class ProjectionJacobian : public ::testing::TestWithParam<bool> {};

TEST_P(ProjectionJacobian, MatchesCentralDifferencesInEveryBlock) {
  ft::FaceBasis basis(ft::load_candide3(kModelPath));
  ft::FaceProjection projection(basis, 63.0, GetParam());
  const ft::StateLayout& L = projection.layout();
  ft::CameraIntrinsics camera{640, 320, 240};
  Eigen::VectorXd x = projection.neutral_state({25 * kDeg, -15 * kDeg, 10 * kDeg}, {30, -20, 600});
  std::srand(3);
  x.segment(L.shape(), L.shape_count) = 0.3 * Eigen::VectorXd::Random(L.shape_count);
  x.segment(L.animation(), L.animation_count) = 0.4 * Eigen::VectorXd::Random(L.animation_count).cwiseAbs();
  x.segment<2>(L.scale()) = Eigen::Vector2d(1.05, 0.93);
  projection.set_corner_shift({-0.3, 0.2});  // the mouth corners' view-dependent blend, as the kernel sets it

  Eigen::Matrix2Xd uv;
  Eigen::MatrixXd J;
  projection.project(x, camera, uv, &J);
  ASSERT_EQ(J.rows(), 136);
  ASSERT_EQ(J.cols(), L.size());

  struct Block { const char* name; int start, size; double step; };
  const Block blocks[] = {{"shape s", L.shape(), L.shape_count, 1e-5},
                          {"animation a", L.animation(), L.animation_count, 1e-5},
                          {"scale c", L.scale(), 2, 1e-6},
                          {"rotation r", L.rotation(), 3, 1e-6},
                          {"translation t", L.translation(), 3, 1e-4}};
  for (const Block& b : blocks) {
    double worst = 0, largest = 0;
    for (int j = b.start; j < b.start + b.size; ++j) {
      Eigen::VectorXd hi = x, lo = x;
      hi[j] += b.step;
      lo[j] -= b.step;
      Eigen::Matrix2Xd uv_hi, uv_lo;
      projection.project(hi, camera, uv_hi, nullptr);
      projection.project(lo, camera, uv_lo, nullptr);
      Eigen::Matrix2Xd diff = (uv_hi - uv_lo) / (2 * b.step);
      Eigen::VectorXd numeric = Eigen::Map<Eigen::VectorXd>(diff.data(), 136);
      worst = std::max(worst, (numeric - J.col(j)).cwiseAbs().maxCoeff());
      largest = std::max(largest, numeric.cwiseAbs().maxCoeff());
    }
    EXPECT_GT(largest, 1e-3) << b.name << ": the block does not move any landmark";
    EXPECT_LT(worst, 1e-5 * std::max(1.0, largest)) << b.name;
  }
  if (L.velocity) {
    EXPECT_EQ(J.rightCols(6).cwiseAbs().maxCoeff(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(MotionModels, ProjectionJacobian, ::testing::Values(false, true));

TEST(Projection, MetricScaleComesFromTheInterpupillaryDistance) {
  ft::FaceBasis basis(ft::load_candide3(kModelPath));
  ft::FaceProjection projection(basis, 63.0, false);
  Eigen::VectorXd x = projection.neutral_state(Eigen::Vector3d::Zero(), {0, 0, 500});
  const ft::StateLayout& L = projection.layout();
  Eigen::VectorXd s = x.segment(L.shape(), L.shape_count);
  Eigen::Matrix3Xd pupils(3, 2);
  pupils.col(0) = basis.left_pupil(s);
  pupils.col(1) = basis.right_pupil(s);
  Eigen::Matrix3Xd cam = projection.to_camera(x, pupils);
  EXPECT_NEAR((cam.col(0) - cam.col(1)).norm(), 63.0, 1e-9);
  x[L.shape() + 5] = 0.7;  // eye separation: the metric face shrinks around the fixed IPD
  cam = projection.to_camera(x, (Eigen::Matrix3Xd(3, 2) << basis.left_pupil(x.head(L.shape_count)),
                                 basis.right_pupil(x.head(L.shape_count))).finished());
  EXPECT_NEAR((cam.col(0) - cam.col(1)).norm(), 63.0, 1e-9);
}

}  // namespace
