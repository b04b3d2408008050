#include "output/unity_pose.h"

#include <cmath>

#include <Eigen/Geometry>

namespace ft {

namespace {

Eigen::Quaterniond state_rotation(const TrackState& s) {
  Eigen::Quaterniond q(s.quaternion[0], s.quaternion[1], s.quaternion[2], s.quaternion[3]);
  if (q.norm() < 1e-6) return Eigen::Quaterniond(1, 0, 0, 0) * Eigen::Quaterniond(0, 1, 0, 0);  // no pose: facing
  return q.normalized();
}

// A rotation conjugated by the reflection x -> -x: the rotation the mirrored
// frame sees. Axis components across the mirror flip, the one along it stays.
UnityQuaternion mirrored_x(const Eigen::Quaterniond& q) {
  Eigen::Quaterniond m = q.w() < 0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  return {static_cast<float>(m.x()), static_cast<float>(-m.y()), static_cast<float>(-m.z()),
          static_cast<float>(m.w())};
}

}  // namespace

UnityQuaternion unity_head_rotation(const TrackState& s) {
  // R = R0 * R_head with R0 = diag(1, -1, -1) (a half turn about x): the
  // head's own turn is R0^T R, in head-frame axes.
  const Eigen::Quaterniond r0(0, 1, 0, 0);
  return mirrored_x(r0.conjugate() * state_rotation(s));
}

UnityQuaternion half_rotation(const UnityQuaternion& q) {
  Eigen::Quaterniond e(q[3], q[0], q[1], q[2]);
  Eigen::Quaterniond half = Eigen::Quaterniond::Identity().slerp(0.5, e.normalized());
  return {static_cast<float>(half.x()), static_cast<float>(half.y()), static_cast<float>(half.z()),
          static_cast<float>(half.w())};
}

UnityHeadInCamera unity_head_in_camera(const TrackState& s) {
  // p_unity = F (R G p_object + t), F = diag(1, -1, 1), G = diag(-1, 1, 1):
  // the rotation F R G as a matrix, then as a quaternion.
  Eigen::Matrix3d r = state_rotation(s).toRotationMatrix();
  Eigen::Matrix3d f = Eigen::Vector3d(1, -1, 1).asDiagonal();
  Eigen::Matrix3d g = Eigen::Vector3d(-1, 1, 1).asDiagonal();
  Eigen::Quaterniond q(Eigen::Matrix3d(f * r * g));
  if (q.w() < 0) q.coeffs() *= -1;
  UnityHeadInCamera out;
  out.position_m = {s.translation_mm[0] / 1000.0f, -s.translation_mm[1] / 1000.0f, s.translation_mm[2] / 1000.0f};
  out.rotation = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
                  static_cast<float>(q.w())};
  return out;
}

}  // namespace ft
