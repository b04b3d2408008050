// Head rotation in the public convention of the C ABI (ft_state.rotation_deg):
//     R = R0 * Ry(yaw) * Rx(-pitch) * Rz(roll),   R0 = diag(1, -1, -1),
// head frame -> camera frame (OpenCV axes). Angles in radians here.
// Thread safety: pure functions.
#pragma once

#include <array>

#include <Eigen/Core>

namespace ft {

Eigen::Matrix3d head_rotation(const Eigen::Vector3d& yaw_pitch_roll);

// dR/d(yaw), dR/d(pitch), dR/d(roll) at the given angles.
std::array<Eigen::Matrix3d, 3> head_rotation_derivatives(const Eigen::Vector3d& yaw_pitch_roll);

// Inverse of head_rotation for a proper rotation matrix; pitch in [-90, 90] deg.
Eigen::Vector3d yaw_pitch_roll_from(const Eigen::Matrix3d& rotation);

}  // namespace ft
