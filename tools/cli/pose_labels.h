// Faces with a known head pose for `facetrack eval-pose` and `learn-geometry`.
//
// Represents: a directory of NAME.jpg (+ optional NAME.pts) and labels.csv in
// the shared format (name,yaw_deg,pitch_deg,roll_deg,x0,y0,z0,...,x67,y67,z67:
// the 68 fitted 3D points in image pixels, 0-based, z larger = nearer the
// camera), and the conversion of its angles to rotations.
// Conventions (PoseConvention), rotations written head frame -> the frame
// "x to the image right, y up, z towards the camera" (facetrack's model frame
// at zero pose, i.e. R0^T of facetrack.h's camera frame):
//   kAflw (the shared data's, AFLW2000-3D Pose_Para): R = Rx(-pitch) Ry(-yaw) Rz(-roll),
//     so pitch > 0 looks up as in facetrack.h, yaw and roll have the opposite signs
//     and the Euler order differs (pitch outermost);
//   kFacetrack: R = Ry(yaw) Rx(-pitch) Rz(roll), facetrack.h's own angles.
// Promises: read_pose_labels() accepts LF and CRLF files and throws ft::Error
// (Status::kIo, Status::kBadModel) naming the line and column of a bad cell.
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace ft::cli {

enum class PoseConvention { kAflw, kFacetrack };

PoseConvention pose_convention_from(const std::string& name);  // "aflw" | "facetrack", else UsageError

struct PoseLabel {
  std::string name;
  Eigen::Vector3d angles_deg;  // yaw, pitch, roll in the label convention
  Eigen::Matrix3Xd points;     // 3 x 68: x, y (pixels, 0-based), z
};

std::vector<PoseLabel> read_pose_labels(const std::string& csv_path);

// Head frame -> (x right, y up, z towards the camera).
Eigen::Matrix3d rotation_from_angles(const Eigen::Vector3d& yaw_pitch_roll_deg, PoseConvention convention);
// The inverse: yaw, pitch, roll (degrees) of a rotation in that convention.
Eigen::Vector3d angles_from_rotation(const Eigen::Matrix3d& rotation, PoseConvention convention);
// facetrack.h's angles (degrees) as a rotation in the same frame.
Eigen::Matrix3d rotation_from_facetrack(const float rotation_deg[3]);

// The usual protocol: all three labelled angles within +-99 degrees.
bool within_protocol(const PoseLabel& label);
// Face `index` belongs to fold `fold` of `folds` (index mod folds); folds = 0: every face.
inline bool in_fold(size_t index, int folds, int fold) { return folds <= 0 || static_cast<int>(index % static_cast<size_t>(folds)) == fold; }

}  // namespace ft::cli
