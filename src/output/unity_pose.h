// Head pose in Unity's convention, for the VMC protocol.
//
// Unity is left-handed: +X right, +Y up, +Z forward, metres. facetrack's head
// frame (+X the subject's left, +Y up, +Z out of the face) becomes an avatar's
// head as Unity sees it with x_unity = -x_head (the avatar's right is the
// subject's right); the camera frame (OpenCV: +X right, +Y down, +Z forward)
// becomes a Unity world with the camera at the origin looking along +Z with
// y_unity = -y_camera. Both are reflections, which is what turns a
// right-handed rotation into the left-handed one Unity applies.
// Thread safety: pure functions.
#pragma once

#include <array>

#include "common/track_state.h"

namespace ft {

// Quaternion x, y, z, w (Unity's order).
using UnityQuaternion = std::array<float, 4>;

// The head's rotation relative to facing the camera, as the local rotation
// of an avatar's head bone: identity when the subject looks straight into the
// camera; a subject turning to their own left turns the avatar to its own left
// (a negative rotation about Unity's +Y).
UnityQuaternion unity_head_rotation(const TrackState& state);

// Half of a rotation (same axis, half the angle): the neck takes half of the
// head's turn and the head bone the other half.
UnityQuaternion half_rotation(const UnityQuaternion& q);

// The head in the camera's Unity world: position in metres and orientation
// (facing the camera it is a half turn about +Y).
struct UnityHeadInCamera {
  std::array<float, 3> position_m;
  UnityQuaternion rotation;
};
UnityHeadInCamera unity_head_in_camera(const TrackState& state);

}  // namespace ft
