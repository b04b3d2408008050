#include "kernel/projection.h"

#include "kernel/rotation.h"

namespace ft {

FaceProjection::FaceProjection(const FaceBasis& basis, double interpupillary_mm, bool velocity)
    : basis_(basis), ipd_mm_(interpupillary_mm) {
  layout_.shape_count = basis.shape_count();
  layout_.animation_count = basis.animation_count();
  layout_.velocity = velocity;
}

Eigen::VectorXd FaceProjection::neutral_state(const Eigen::Vector3d& ypr, const Eigen::Vector3d& t_mm) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(layout_.size());
  x.segment<2>(layout_.scale()).setOnes();
  x.segment<3>(layout_.rotation()) = ypr;
  x.segment<3>(layout_.translation()) = t_mm;
  return x;
}

double FaceProjection::mm_per_unit(const Eigen::VectorXd& s) const {
  return ipd_mm_ / (basis_.left_pupil(s) - basis_.right_pupil(s)).norm();
}

Eigen::Matrix3d FaceProjection::scale_matrix(const Eigen::VectorXd& x) const {
  Eigen::VectorXd s = x.segment(layout_.shape(), layout_.shape_count);
  Eigen::Vector2d c = x.segment<2>(layout_.scale());
  return mm_per_unit(s) * Eigen::Vector3d(1.0, c[0], c[1]).asDiagonal();
}

Eigen::Matrix3Xd FaceProjection::to_camera(const Eigen::VectorXd& x, const Eigen::Matrix3Xd& model_points) const {
  Eigen::Matrix3d rc = head_rotation(x.segment<3>(layout_.rotation())) * scale_matrix(x);
  return (rc * model_points).colwise() + Eigen::Vector3d(x.segment<3>(layout_.translation()));
}

Eigen::Matrix3Xd FaceProjection::model_landmarks(const Eigen::VectorXd& x, bool view_dependent) const {
  const Eigen::VectorXd s = x.segment(layout_.shape(), layout_.shape_count);
  const Eigen::VectorXd a = x.segment(layout_.animation(), layout_.animation_count);
  Eigen::Matrix3Xd model = basis_.landmarks(s, a);
  if (neutral_offset_.cols() == model.cols()) model += neutral_offset_;
  if (!view_dependent) return model;
  const Eigen::VectorXd slide =
      basis_.corner_slide_mean() + basis_.corner_slide_shape() * s + basis_.corner_slide_animation() * a;
  for (size_t j = 0; j < FaceBasis::kMouthCorners.size(); ++j)
    model.col(FaceBasis::kMouthCorners[j]) += corner_shift_[static_cast<Eigen::Index>(j)] *
                                              slide.segment<3>(3 * static_cast<Eigen::Index>(j));
  return model;
}

Eigen::Matrix3Xd FaceProjection::camera_landmarks(const Eigen::VectorXd& x, bool view_dependent) const {
  return to_camera(x, model_landmarks(x, view_dependent));
}

Eigen::Matrix2Xd project_points(const Eigen::Matrix3Xd& p, const CameraIntrinsics& camera) {
  Eigen::Matrix2Xd uv(2, p.cols());
  for (Eigen::Index i = 0; i < p.cols(); ++i) {
    uv(0, i) = camera.focal_px * p(0, i) / p(2, i) + camera.principal_x;
    uv(1, i) = camera.focal_px * p(1, i) / p(2, i) + camera.principal_y;
  }
  return uv;
}

void FaceProjection::project(const Eigen::VectorXd& x, const CameraIntrinsics& camera, Eigen::Matrix2Xd& uv,
                             Eigen::MatrixXd* jacobian) const {
  const StateLayout& L = layout_;
  const Eigen::VectorXd s = x.segment(L.shape(), L.shape_count);
  const Eigen::VectorXd a = x.segment(L.animation(), L.animation_count);
  const Eigen::Vector3d ypr = x.segment<3>(L.rotation());
  const Eigen::Vector2d c = x.segment<2>(L.scale());
  const Eigen::Matrix3Xd model = model_landmarks(x);
  const Eigen::Matrix3d rot = head_rotation(ypr);
  const Eigen::Vector3d aspect(1.0, c[0], c[1]);
  const Eigen::Vector3d pupil_delta = basis_.left_pupil(s) - basis_.right_pupil(s);
  const double pupil_distance = pupil_delta.norm();
  const double k = ipd_mm_ / pupil_distance;
  const Eigen::Matrix3d rc = rot * (k * aspect.asDiagonal().toDenseMatrix());
  const Eigen::Matrix3Xd cam = (rc * model).colwise() + Eigen::Vector3d(x.segment<3>(L.translation()));
  uv = project_points(cam, camera);
  if (jacobian == nullptr) return;

  // Shared pieces of eq. 18-20: dR/dr, dk/ds, and the model bases.
  const auto d_rot = head_rotation_derivatives(ypr);
  const Eigen::RowVectorXd dk_ds = -ipd_mm_ / (pupil_distance * pupil_distance * pupil_distance) *
                                   pupil_delta.transpose() *
                                   (basis_.left_pupil_shape() - basis_.right_pupil_shape());
  const Eigen::MatrixXd& shape = basis_.landmark_shape();
  const Eigen::MatrixXd& anim = basis_.landmark_animation();
  const Eigen::Matrix3d r_aspect = rot * aspect.asDiagonal().toDenseMatrix();

  Eigen::MatrixXd& J = *jacobian;
  J.setZero(2 * kLandmarkCount, L.size());
  for (int i = 0; i < kLandmarkCount; ++i) {
    const Eigen::Vector3d p = cam.col(i), b = model.col(i);
    // Pinhole derivative d(u, v)/d(X, Y, Z).
    Eigen::Matrix<double, 2, 3> dpi;
    const double inv_z = 1.0 / p.z();
    dpi << camera.focal_px * inv_z, 0, -camera.focal_px * p.x() * inv_z * inv_z,
        0, camera.focal_px * inv_z, -camera.focal_px * p.y() * inv_z * inv_z;
    auto rows = J.middleRows(2 * i, 2);
    const Eigen::Matrix<double, 2, 3> dpi_rc = dpi * rc;
    // d/ds: the basis moves the point, and k(s) rescales the whole model.
    rows.middleCols(L.shape(), L.shape_count) =
        dpi_rc * shape.middleRows(3 * i, 3) + (dpi * (r_aspect * b)) * dk_ds;
    rows.middleCols(L.animation(), L.animation_count) = dpi_rc * anim.middleRows(3 * i, 3);
    for (size_t j = 0; j < FaceBasis::kMouthCorners.size(); ++j) {
      if (FaceBasis::kMouthCorners[j] != i) continue;
      const Eigen::Index row = 3 * static_cast<Eigen::Index>(j);
      const double dw = corner_shift_[static_cast<Eigen::Index>(j)];
      rows.middleCols(L.shape(), L.shape_count) += dw * dpi_rc * basis_.corner_slide_shape().middleRows(row, 3);
      rows.middleCols(L.animation(), L.animation_count) += dw * dpi_rc * basis_.corner_slide_animation().middleRows(row, 3);
    }
    rows.col(L.scale()) = dpi * (rot * Eigen::Vector3d(0, k * b.y(), 0));
    rows.col(L.scale() + 1) = dpi * (rot * Eigen::Vector3d(0, 0, k * b.z()));
    const Eigen::Vector3d scaled = k * aspect.cwiseProduct(b);
    for (int r = 0; r < 3; ++r) rows.col(L.rotation() + r) = dpi * (d_rot[static_cast<size_t>(r)] * scaled);
    rows.middleCols<3>(L.translation()) = dpi;
  }
}

}  // namespace ft
