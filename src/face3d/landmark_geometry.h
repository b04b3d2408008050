// Where the 68 landmarks sit on the neutral model face, learned from real faces.
//
// Represents: the 3D positions (Candide-3 model frame and units, neutral face,
// before shape and animation units) of the iBUG 68 landmarks, as learned from
// faces whose 3D landmarks and head pose are known (AFLW2000-3D's fitted 3D
// points), and the learner that makes them. Candide-3's own vertices put the
// landmarks where a hand-made wireframe has them; on real faces that left the
// tracker reading level heads as pitched up by ~11 degrees (issue 22). The
// learned positions also carry the data set's head frame, so "level" (zero
// pitch) is where the labels put it.
// The shape and animation units still act on these points through the
// correspondence table's blends (face_basis.h), so only the neutral position
// moves.
// Requires: for learning, at least one face with finite points and an
// orthonormal rotation.
// Promises: learn_neutral_landmarks() returns finite positions or throws
// ft::Error(Status::kInvalidArgument); read_landmark_geometry() throws
// Status::kIo / Status::kBadModel naming the file and line.
// Thread safety: pure functions and constant data.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "face3d/candide_model.h"

namespace ft {

// One face for learning: its 68 points in a right-handed camera-like frame
// (x to the image right, y up, z towards the camera; any scale and origin) and
// the rotation that takes the head frame (level head looking at the camera)
// into that frame: p = s R q + t.
struct PosedLandmarks3d {
  Eigen::Matrix3Xd points;  // 3 x 68
  Eigen::Matrix3d rotation;
  // Optional: the same face's 68 points as annotated by hand in 2D (x right,
  // y up, same frame and units as points' x, y), for kRefinedOn2d.
  Eigen::Matrix2Xd annotated;
};

enum class GeometryVariant {
  kLearnedPositions,  // the mean real face, scaled and moved (not turned) onto Candide's landmarks
  kLevelReference,    // Candide's landmarks, turned so that the mean real face's level is level
  // kLearnedPositions refined so that, turned by each face's known rotation and
  // projected (weak perspective: per-face scale and shift fitted), they best
  // match the hand-annotated 2D points (alternating least squares): the
  // convention a 300-W-trained landmark detector follows (e.g. the jaw on the
  // visible outline), not the fitted 3D face's.
  kRefinedOn2d,
};

// Candide-3's own neutral landmark positions (the correspondence table's blends), 3 x 68.
Eigen::Matrix3Xd candide_landmarks(const CandideModel& model);

// Learns the neutral positions from posed faces: each face is turned back into
// its head frame and normalised (centroid, RMS size of the points off the
// jaw), the faces are averaged, and the mean is placed on Candide's landmarks
// by scale and translation (least squares over the points off the jaw).
// kLevelReference keeps Candide's geometry and only turns it by the rotation
// that best aligns it with that mean (about the centroid).
Eigen::Matrix3Xd learn_neutral_landmarks(const std::vector<PosedLandmarks3d>& faces, const CandideModel& model,
                                         GeometryVariant variant);

// The positions shipped with the library (learned_landmarks.cpp, written by
// `facetrack learn-geometry --cpp`).
Eigen::Matrix3Xd shipped_neutral_landmarks();
// The positions the kernel fits the landmark stage's own points with on
// near-frontal faces (learned_stage_landmarks.cpp, written by `facetrack
// learn-geometry --pts-dir PREDICTIONS --cpp F --cpp-function
// landmark_stage_neutral_landmarks`): the same learner on the landmark model's
// predictions, whose points follow a nod at less of its swing than the
// annotation's (docs/kernel.md, "Real faces"; FaceKernel::set_source_geometry).
Eigen::Matrix3Xd landmark_stage_neutral_landmarks();

// Text form: 68 lines "x y z" (model units), '#' comments.
void write_landmark_geometry(const std::string& path, const Eigen::Matrix3Xd& positions, const std::string& comment);
Eigen::Matrix3Xd read_landmark_geometry(const std::string& path);
// C++ source form of the shipped table (learned_landmarks.cpp).
// function: the name of the function it defines (shipped_neutral_landmarks or landmark_stage_neutral_landmarks).
void write_landmark_geometry_cpp(const std::string& path, const Eigen::Matrix3Xd& positions, const std::string& comment,
                                 const std::string& function = "shipped_neutral_landmarks");

}  // namespace ft
