#include "kernel/rotation.h"

#include <algorithm>
#include <cmath>

namespace ft {

namespace {

Eigen::Matrix3d rot_x(double t) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t);
  return m;
}
Eigen::Matrix3d rot_y(double t) {
  Eigen::Matrix3d m;
  m << std::cos(t), 0, std::sin(t), 0, 1, 0, -std::sin(t), 0, std::cos(t);
  return m;
}
Eigen::Matrix3d rot_z(double t) {
  Eigen::Matrix3d m;
  m << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  return m;
}
// Derivatives of the elementary rotations with respect to their angle.
Eigen::Matrix3d d_rot_x(double t) {
  Eigen::Matrix3d m;
  m << 0, 0, 0, 0, -std::sin(t), -std::cos(t), 0, std::cos(t), -std::sin(t);
  return m;
}
Eigen::Matrix3d d_rot_y(double t) {
  Eigen::Matrix3d m;
  m << -std::sin(t), 0, std::cos(t), 0, 0, 0, -std::cos(t), 0, -std::sin(t);
  return m;
}
Eigen::Matrix3d d_rot_z(double t) {
  Eigen::Matrix3d m;
  m << -std::sin(t), -std::cos(t), 0, std::cos(t), -std::sin(t), 0, 0, 0, 0;
  return m;
}

const Eigen::Matrix3d& r0() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return m;
}

}  // namespace

Eigen::Matrix3d head_rotation(const Eigen::Vector3d& ypr) {
  return r0() * rot_y(ypr[0]) * rot_x(-ypr[1]) * rot_z(ypr[2]);
}

std::array<Eigen::Matrix3d, 3> head_rotation_derivatives(const Eigen::Vector3d& ypr) {
  Eigen::Matrix3d ry = rot_y(ypr[0]), rx = rot_x(-ypr[1]), rz = rot_z(ypr[2]);
  return {r0() * d_rot_y(ypr[0]) * rx * rz,
          -(r0() * ry * d_rot_x(-ypr[1]) * rz),  // chain rule through -pitch
          r0() * ry * rx * d_rot_z(ypr[2])};
}

Eigen::Vector3d yaw_pitch_roll_from(const Eigen::Matrix3d& rotation) {
  // M = Ry(a) Rx(b) Rz(c): M(1,2) = -sin b, M(0,2) = sin a cos b, M(2,2) = cos a cos b,
  // M(1,0) = cos b sin c, M(1,1) = cos b cos c.
  Eigen::Matrix3d m = r0().transpose() * rotation;
  double b = std::asin(std::clamp(-m(1, 2), -1.0, 1.0));
  double a = std::atan2(m(0, 2), m(2, 2));
  double c = std::atan2(m(1, 0), m(1, 1));
  return {a, -b, c};
}

}  // namespace ft
