// ft::FaceProjection - the measurement model h(x) of the paper (eq. 7-10) and
// its analytic Jacobian (eq. 18-20).
//
// Represents, for the state vector of eq. 12, x = [s, a, c, r, t] (+ pose
// velocity with the constant-velocity model, which h ignores):
//   b_m = g + S s + A a                     (eq. 7, model units, FaceBasis)
//   b_w = R(r) C(s, c) b_m + t              (eq. 8, camera frame, mm)
//   C   = k(s) diag(1, c_y, c_z),  k(s) = ipd_mm / |pupil_L(s) - pupil_R(s)|
//   u   = f X / Z + p_x,  v = f Y / Z + p_y (eq. 9-10: the camera frame is the
//                                            world frame, pinhole intrinsics)
// The overall scale of C trades exactly against t under a pinhole camera
// (scaling a scene and its distance together leaves the image unchanged), so
// it is not a free state: it is fixed by the user's interpupillary distance,
// and c keeps only the face's height and depth relative to its width.
// Requires: a state whose depth Z > 0 for every landmark (the kernel checks).
// Promises: project() fills the 2 x 68 image points and, when asked, the
// 136 x n Jacobian (row 2*i for u_i, 2*i+1 for v_i), exact to rounding.
// Thread safety: const methods are reentrant.
#pragma once

#include <Eigen/Core>

#include "face3d/face_basis.h"

namespace ft {

struct CameraIntrinsics {
  double focal_px = 0;
  double principal_x = 0, principal_y = 0;
};

// Where each block of eq. 12 lives in the state vector.
struct StateLayout {
  int shape_count = 0, animation_count = 0;
  bool velocity = false;  // constant-velocity model: 6 pose rates after t

  int shape() const { return 0; }
  int animation() const { return shape_count; }
  int scale() const { return shape_count + animation_count; }  // c_y, c_z
  int rotation() const { return scale() + 2; }                 // yaw, pitch, roll (rad)
  int translation() const { return rotation() + 3; }           // mm
  int pose_velocity() const { return translation() + 3; }      // rad/s, mm/s
  int size() const { return pose_velocity() + (velocity ? 6 : 0); }
};

class FaceProjection {
 public:
  FaceProjection(const FaceBasis& basis, double interpupillary_mm, bool velocity);

  const StateLayout& layout() const { return layout_; }
  const FaceBasis& basis() const { return basis_; }

  // The neutral state at a given pose: s = a = 0, c = (1, 1).
  Eigen::VectorXd neutral_state(const Eigen::Vector3d& ypr, const Eigen::Vector3d& t_mm) const;

  // Millimetres per model unit for shape s (the metric scale k(s)).
  double mm_per_unit(const Eigen::VectorXd& s) const;

  // View-dependent shift of the two outer mouth corners' blend weights
  // (FaceBasis::kMouthCorners order), a parameter of h(x) like the camera:
  // the kernel sets it per frame from the pose (FaceKernel), 0 = the table's
  // fixed blends.
  void set_corner_shift(const Eigen::Vector2d& dw) { corner_shift_ = dw; }
  const Eigen::Vector2d& corner_shift() const { return corner_shift_; }
  // Offset of the 68 neutral landmarks (3 x 68, model units), another parameter
  // of h(x) the kernel sets per frame: the landmark source's own geometry near
  // frontal (FaceKernel::set_source_geometry). Empty = the basis's table alone.
  void set_neutral_offset(const Eigen::Matrix3Xd& offset) { neutral_offset_ = offset; }

  // Landmarks in the model (model units) and camera frame (3 x 68, mm), with
  // the corner shift unless view_dependent is false.
  Eigen::Matrix3Xd model_landmarks(const Eigen::VectorXd& x, bool view_dependent = true) const;
  Eigen::Matrix3Xd camera_landmarks(const Eigen::VectorXd& x, bool view_dependent = true) const;
  // Any model-unit points (e.g. the whole mesh) in the camera frame, mm.
  Eigen::Matrix3Xd to_camera(const Eigen::VectorXd& x, const Eigen::Matrix3Xd& model_points) const;

  // Image points (2 x 68) and optionally the Jacobian d(u, v)/dx (136 x n).
  void project(const Eigen::VectorXd& x, const CameraIntrinsics& camera, Eigen::Matrix2Xd& uv,
               Eigen::MatrixXd* jacobian) const;

 private:
  Eigen::Matrix3d scale_matrix(const Eigen::VectorXd& x) const;

  const FaceBasis& basis_;
  double ipd_mm_;
  StateLayout layout_;
  Eigen::Vector2d corner_shift_ = Eigen::Vector2d::Zero();
  Eigen::Matrix3Xd neutral_offset_;  // 3 x 68 or empty
};

// Pinhole projection of camera-frame points (no Jacobian).
Eigen::Matrix2Xd project_points(const Eigen::Matrix3Xd& camera_points, const CameraIntrinsics& camera);

}  // namespace ft
